// The parsers that read files take a path: each fuzz input is written to one file in /dev/shm
// (memory, so a run stays fast) that the target then hands over.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <string>

inline std::string fuzzInputFile(const uint8_t* data, size_t size, const char* suffix) {
    static const std::string path = "/dev/shm/livgm-fuzz-" + std::to_string(::getpid()) + suffix;
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        if (size > 0) std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    return path;
}
