// SPDX-License-Identifier: MIT
// How the process gets its memory. Camera frames and chunks are megabytes each; by default glibc
// maps every such buffer fresh from the kernel and unmaps it when freed, so each frame pays page
// faults on first touch (a quarter of the recorder's time at full rate). Keeping them in the heap
// lets the next frame reuse the pages.
#pragma once

namespace livgm::core {

// Call once at the start of main, before any thread starts.
void keepLargeBuffersInHeap();

}  // namespace livgm::core
