# Run at install time (install(SCRIPT) from FocusdepthPackage.cmake), when the prefix is known: the systemd units
# with ExecStart at <prefix>/bin and the deployment at <sysconfdir>/focusdepth/deployment.yaml, and that deployment
# (deploy/config/local.yaml) with its DDS profile and scene in <prefix>/share/focusdepth. DESTDIR is honoured by
# file(INSTALL) itself.
# Given: FD_SOURCE_DIR (the source tree), FD_STAGING_DIR (where the filled-in files are written first).

# GNUInstallDirs' rule: /etc for the /usr prefix, <prefix>/etc otherwise.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(fd_sysconfdir /etc)
else()
  set(fd_sysconfdir ${CMAKE_INSTALL_PREFIX}/etc)
endif()
set(FOCUSDEPTH_BINDIR ${CMAKE_INSTALL_PREFIX}/bin)
set(FOCUSDEPTH_CONFIG ${fd_sysconfdir}/focusdepth/deployment.yaml)
set(fd_datadir ${CMAKE_INSTALL_PREFIX}/share/focusdepth)

file(GLOB fd_units ${FD_SOURCE_DIR}/deploy/systemd/*.service ${FD_SOURCE_DIR}/deploy/systemd/*.target)
file(REMOVE_RECURSE ${FD_STAGING_DIR})
foreach(unit ${fd_units})
  get_filename_component(name ${unit} NAME)
  configure_file(${unit} ${FD_STAGING_DIR}/systemd/${name} @ONLY)
endforeach()
file(INSTALL ${FD_STAGING_DIR}/systemd/ DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/systemd/system)

# The deployment's paths are relative to its own folder in the source tree (../dds, ../scenes): made absolute.
file(READ ${FD_SOURCE_DIR}/deploy/config/local.yaml deployment)
foreach(dir dds scenes)
  string(FIND "${deployment}" " ../${dir}/" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "deploy/config/local.yaml names nothing in ../${dir}/: update InstallSystemFiles.cmake")
  endif()
  string(REPLACE " ../${dir}/" " ${fd_datadir}/${dir}/" deployment "${deployment}")
endforeach()
# A DDS Security folder of the checkout's out/ (branch security's local.yaml), when named: the ECU's own, beside
# the deployment (its identities are made per ECU, never shipped).
string(REPLACE " ../../out/security " " ${fd_sysconfdir}/focusdepth/security " deployment "${deployment}")
file(WRITE ${FD_STAGING_DIR}/etc/deployment.yaml
     "# Installed from deploy/config/local.yaml: edit for this ECU (the package keeps your changes).\n${deployment}")
file(INSTALL ${FD_STAGING_DIR}/etc/deployment.yaml DESTINATION ${fd_sysconfdir}/focusdepth)
