# Debian package of the app, depending on Debian 12's own libraries (see scripts/setup).
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "parallax")
set(CPACK_PACKAGE_CONTACT "Parallax developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Ground control station for perception-aware UAV exploration")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
