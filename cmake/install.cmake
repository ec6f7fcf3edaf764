# What `cmake --install` puts where, and the Debian package CPack makes of it (issue 16):
# the program, the units, the udev rules, the system user and data directory, example rig
# descriptions, network and ptp4l files, the scenes of the synthetic world and the docs.
# Nothing is enabled: the operator enables livgm-rig.target on the rig.
include(GNUInstallDirs)

install(TARGETS livgm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY sim/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/livgm)
install(FILES hw/rigs/avia.yaml hw/rigs/sim.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/livgm/rigs)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Debian's copyright file and (a native package's) changelog, compressed as policy wants it.
install(FILES cmake/debian/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
execute_process(COMMAND gzip -9nc ${CMAKE_CURRENT_SOURCE_DIR}/cmake/debian/changelog
                OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

# systemd: units, the ptp4l@lidar0 drop-in, the user and the data directory.
set(LIVGM_SYSTEMD_DIR lib/systemd/system)
install(FILES systemd/livgm-record.service systemd/livgm-syncd.service systemd/livgm-rig.target
        DESTINATION ${LIVGM_SYSTEMD_DIR})
install(FILES "systemd/ptp4l@lidar0.service.d/livgm.conf" DESTINATION "${LIVGM_SYSTEMD_DIR}/ptp4l@lidar0.service.d")
install(FILES cmake/debian/livgm.sysusers DESTINATION lib/sysusers.d RENAME livgm.conf)
install(FILES cmake/debian/livgm.tmpfiles DESTINATION lib/tmpfiles.d RENAME livgm.conf)
install(FILES udev/99-livgm.rules DESTINATION lib/udev/rules.d)
# The links are the rig's to set up: examples to copy into /etc/systemd/network.
install(DIRECTORY systemd/network/ DESTINATION ${CMAKE_INSTALL_DATADIR}/livgm/network)
# ptp4l's file for the LiDAR port: the package's postinst puts a copy in /etc/livgm (where the
# ptp4l@lidar0 drop-in reads it) unless one is there.
install(FILES systemd/linuxptp/ptp4l-lidar.conf DESTINATION ${CMAKE_INSTALL_DATADIR}/livgm/linuxptp)
# The units name /usr/bin/livgm, the package's path; another prefix gets its own.
install(CODE "
    set(bin \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/livgm\")
    foreach(unit livgm-record.service livgm-syncd.service)
        set(file \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${LIVGM_SYSTEMD_DIR}/\${unit}\")
        file(READ \"\${file}\" text)
        string(REPLACE \"/usr/bin/livgm\" \"\${bin}\" text \"\${text}\")
        file(WRITE \"\${file}\" \"\${text}\")
    endforeach()")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME livgm)
set(CPACK_PACKAGE_VENDOR "LIV-GaussMap rig stack")
set(CPACK_PACKAGE_CONTACT "LIV-GaussMap rig stack developers <livgm@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Handheld LiDAR-inertial-visual rig: drivers, sync, recorder, mapping")
# CPack puts the summary on the first line and indents these.
set(CPACK_PACKAGE_DESCRIPTION "Drivers for the Livox Avia, Aravis cameras, the RealSense L515 (V4L2)
and a CAN IMU, the GPIO trigger and PTP sync service, an MCAP recorder,
LiDAR-inertial odometry and a Gaussian map trainer, as systemd services
for the rig.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # livgm_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Depends from dpkg-shlibdeps; a cross build passes the result itself (LIVGM_DEB_DEPENDS, from
# scripts/cross-build), since the host's dpkg database knows no package of the target's libraries.
if(LIVGM_DEB_DEPENDS)
    set(CPACK_DEBIAN_PACKAGE_DEPENDS "${LIVGM_DEB_DEPENDS}")
else()
    set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
endif()
set(CPACK_STRIP_FILES ON)  # the release build keeps its debug info; the package does not
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "linuxptp, gpiod")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${CMAKE_CURRENT_SOURCE_DIR}/cmake/debian/postinst;${CMAKE_CURRENT_SOURCE_DIR}/cmake/debian/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
