# What `cmake --install` and `make package` (CPack, a Debian package) put where, besides the executables (each
# fd_executable installs itself to bin/):
#   share/focusdepth/{dds,scenes,config}  deploy/'s data files, found at run time relative to the executable
#                                         (common/program/data_dir.hpp); share/focusdepth/idl the IDL
#   lib/systemd/system                    the units, their ExecStart at this prefix's bin/ (InstallSystemFiles.cmake)
#   lib/sysusers.d/focusdepth.conf        the system user the units run as (the .deb's postinst creates it)
#   lib/udev/rules.d                      the Lens Driver (03eb:2018) for group dialout (lens_control's libusb/tty)
#   etc/focusdepth/deployment.yaml        deploy/config/local.yaml pointing at share/focusdepth (a conffile)
#   bin/focusdepth-demo                   deploy/scripts/demo.sh: `make demo` against the installed tree
#   include/focusdepth, lib/cmake/focusdepth  the interface package: find_package(focusdepth CONFIG) gives
#                                         focusdepth::interface (IDL types + topic table), ::brake, ::depth
include(CMakePackageConfigHelpers)

set(FOCUSDEPTH_DATADIR ${CMAKE_INSTALL_DATADIR}/focusdepth)
install(DIRECTORY deploy/dds deploy/scenes deploy/config DESTINATION ${FOCUSDEPTH_DATADIR})
install(PROGRAMS deploy/scripts/demo.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME focusdepth-demo)
# DDS Security's PKI script (branch security), which the installed demo and an ECU's setup run; it needs openssl.
set(fd_pki ${PROJECT_SOURCE_DIR}/deploy/security/focusdepth-pki)
if(EXISTS ${fd_pki})
  install(PROGRAMS ${fd_pki} DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(FILES LICENSE README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)

# The units and /etc's deployment name paths of the prefix installed to, which is known only at install time
# (cmake --install --prefix, CPack's /usr): the script fills them in then.
install(CODE "set(FD_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")\nset(FD_STAGING_DIR \"${PROJECT_BINARY_DIR}/install-configured\")")
install(SCRIPT cmake/InstallSystemFiles.cmake)
# lib/, not CMAKE_INSTALL_LIBDIR (lib/<multiarch> on Debian): where systemd-sysusers and udev look.
install(FILES deploy/sysusers/focusdepth.conf DESTINATION lib/sysusers.d)
install(FILES deploy/udev/70-focusdepth-lens-driver.rules DESTINATION lib/udev/rules.d)

# --- The interface package -------------------------------------------------------------------------------------
if(TARGET focusdepth_idl)
  set(fd_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/focusdepth)
  set(fd_include_dir ${CMAKE_INSTALL_INCLUDEDIR}/focusdepth)

  # focusdepth::interface: the DDS types (fastddsgen's output and a library of it), the topic table, the version.
  add_library(focusdepth_interface INTERFACE)
  target_link_libraries(focusdepth_interface INTERFACE focusdepth_idl focusdepth_program)
  target_include_directories(focusdepth_interface INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/common>
                                                            $<INSTALL_INTERFACE:${fd_include_dir}>)
  set(fd_exported focusdepth_interface focusdepth_idl focusdepth_config focusdepth_optics focusdepth_brake
                  focusdepth_depth focusdepth_program)
  foreach(t ${fd_exported})
    string(REPLACE "focusdepth_" "" short ${t})
    set_target_properties(${t} PROPERTIES EXPORT_NAME ${short})
  endforeach()
  install(TARGETS ${fd_exported} EXPORT focusdepthTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/focusdepth)
  install(EXPORT focusdepthTargets NAMESPACE focusdepth:: DESTINATION ${fd_cmake_dir})

  # The headers of the exported modules, as the code includes them ("brake/brake_decision.hpp"); topics.hpp is
  # the only one of dds/ (pure data: the rest of dds/ is the project's own Fast DDS wrapping).
  foreach(module config optics brake depth)
    file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/common ${PROJECT_SOURCE_DIR}/common/${module}/*.hpp)
    foreach(header ${headers})  # depth/model/focus_curve_fitter.hpp keeps its folder
      get_filename_component(dir ${header} DIRECTORY)
      install(FILES common/${header} DESTINATION ${fd_include_dir}/${dir})
    endforeach()
  endforeach()
  install(FILES common/dds/topics.hpp DESTINATION ${fd_include_dir}/dds)
  install(FILES ${PROJECT_BINARY_DIR}/common/program/generated/program/version.hpp common/program/error.hpp
          DESTINATION ${fd_include_dir}/program)  # error.hpp: config_error.hpp's base (InputError)
  install(FILES ${PROJECT_BINARY_DIR}/idl/generated/focusdepth.h ${PROJECT_BINARY_DIR}/idl/generated/focusdepthPubSubTypes.h
          DESTINATION ${fd_include_dir}/idl)
  install(FILES idl/focusdepth.idl DESTINATION ${FOCUSDEPTH_DATADIR}/idl)

  configure_package_config_file(cmake/focusdepthConfig.cmake.in ${PROJECT_BINARY_DIR}/focusdepthConfig.cmake
                                INSTALL_DESTINATION ${fd_cmake_dir} PATH_VARS FOCUSDEPTH_DATADIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/focusdepthConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/focusdepthConfig.cmake ${PROJECT_BINARY_DIR}/focusdepthConfigVersion.cmake
          DESTINATION ${fd_cmake_dir})
endif()

# --- The Debian package (make package) ------------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME focusdepth)
set(CPACK_PACKAGE_VENDOR focusdepth)
set(CPACK_PACKAGE_CONTACT "focusdepth maintainers <focusdepth@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "dense depth from focus for automotive active safety")
set(CPACK_PACKAGE_DESCRIPTION "Depth from a focal sweep of a tunable lens, as DDS services (lens_control, acquisition,
focus_measure, depth_fit, brake_monitor) with systemd units, the focusdepth command line, the simulators
(lens_emulator, fake_camera), focusdepth-demo, and the interface package for consumers
(find_package(focusdepth CONFIG): the IDL types, the topic table, the brake rules, offline depth).")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # focusdepth_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries' packages from dpkg-shlibdeps; then what the scripts run: focusdepth-demo's netns
# (unshare from util-linux, ip from iproute2). The fake camera's GenICam description is inside libaravis.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The postinst makes the services' user with systemd-sysusers (package systemd provides it) or adduser.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "bash, util-linux, iproute2, systemd-sysusers | adduser")
if(EXISTS ${fd_pki})
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", openssl")
endif()
# A consumer building against the interface package (lib/cmake/focusdepth) needs the headers of its dependencies.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libfastrtps-dev, libfastcdr-dev, libopencv-dev, libeigen3-dev, libceres-dev, libyaml-cpp-dev")
# Maintainer scripts: postinst makes the user and reloads udev and systemd, postrm reloads them (deploy/debian/).
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/debian/conffiles ${PROJECT_SOURCE_DIR}/deploy/debian/postinst
                                       ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)  # 0755 scripts, 0644 conffiles, as dpkg wants them
file(WRITE ${PROJECT_BINARY_DIR}/debian/conffiles "/etc/focusdepth/deployment.yaml\n")
include(CPack)
