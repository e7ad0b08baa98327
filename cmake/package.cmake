# Install layout and the Debian package (CPack DEB): scripts/package, docs/packaging.md.
#   /usr/bin                  twinsightd, twinsight
#   /etc/twinsight            twinsight.yaml (a conffile)
#   /lib/systemd/system       twinsight.service
#   /usr/share/twinsight      data/ (models, camera, robot_model, wireshark dissectors), scenarios;
#                             the installed binaries find it beside their bin folder
#                             (core/paths.hpp), whatever root the package is unpacked into
#   /usr/share/doc/twinsight  README.md, copyright, changelog.gz
#   /usr/share/man/man1       twinsightd.1.gz, twinsight.1.gz
#   /var/lib/twinsight        state, made by the unit's StateDirectory= for its dynamic user
# The config and the unit go to absolute paths (the daemon and the unit name them), so one
# build tree of any CMAKE_INSTALL_PREFIX packages the same .deb.
include(GNUInstallDirs)
set(TWINSIGHT_CONFIG_INSTALL_DIR /etc/twinsight CACHE PATH "Where the config is installed")
set(TWINSIGHT_UNIT_INSTALL_DIR /lib/systemd/system CACHE PATH "Where the systemd unit is installed")

install(TARGETS twinsightd twinsight_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES config/twinsight.yaml DESTINATION ${TWINSIGHT_CONFIG_INSTALL_DIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/twinsight)
install(DIRECTORY config/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/twinsight/scenarios)
install(FILES systemd/twinsight.service DESTINATION ${TWINSIGHT_UNIT_INSTALL_DIR})

# Debian wants the changelog and the man pages compressed with gzip -9n (no name, no time).
set(pkg_gen ${CMAKE_BINARY_DIR}/packaging)
file(MAKE_DIRECTORY ${pkg_gen})
foreach(f changelog man/twinsightd.1 man/twinsight.1)
  get_filename_component(name ${f} NAME)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${CMAKE_CURRENT_SOURCE_DIR}/scripts/packaging/${f})
  execute_process(COMMAND gzip -9nc ${CMAKE_CURRENT_SOURCE_DIR}/scripts/packaging/${f}
                  OUTPUT_FILE ${pkg_gen}/${name}.gz RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gzip ${f} failed")
  endif()
endforeach()
install(FILES README.md scripts/packaging/copyright ${pkg_gen}/changelog.gz
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/twinsight)
install(FILES ${pkg_gen}/twinsightd.1.gz ${pkg_gen}/twinsight.1.gz
        DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME twinsight)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT
    "twinsight maintainers <maintainers@users.noreply.twinsight.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "tracks and identifies teammate humanoid soccer robots")
# The synopsis is CPACK_PACKAGE_DESCRIPTION_SUMMARY; this is the extended description.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "twinsightd reads a robot's camera, detects the humanoid robots in view,
tracks them and tells the identical-looking teammates apart by matching
the headings it sees with the headings each robot broadcasts (NimbRo topic
transport). It multicasts the fused poses in an authenticated packet.
The package holds the daemon and its systemd unit, the twinsight tools, the
shipped models and robot model, and Wireshark dissectors of both wire formats.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends: from the binaries (dpkg-shlibdeps)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_SOURCE_DIR}/scripts/packaging/deb/conffiles
    ${CMAKE_CURRENT_SOURCE_DIR}/scripts/packaging/deb/postinst
    ${CMAKE_CURRENT_SOURCE_DIR}/scripts/packaging/deb/prerm
    ${CMAKE_CURRENT_SOURCE_DIR}/scripts/packaging/deb/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
include(CPack)
