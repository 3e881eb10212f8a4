# Images of a photo set: EXIF (camera, focal length, GPS) through libexiv2,
# JPEG structure checks, and tar/zip archives of images through libarchive.
# Both libraries stay inside the .cpp files: no header here includes them.
find_package(exiv2 CONFIG REQUIRED)   # Debian libexiv2-dev 0.27: target exiv2lib
find_package(LibArchive REQUIRED)     # Debian libarchive-dev 3.6: LibArchive::LibArchive
asbuilt_module(image
  DEPS asbuilt::common
  PRIVATE_DEPS exiv2lib LibArchive::LibArchive
  TEST_DEPS LibArchive::LibArchive)
