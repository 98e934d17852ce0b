find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
# OpenCV's image codecs decode the textures of HM3D's textured semantic meshes.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
# libzip reads Sweet Home 3D furniture catalogues (.sh3f: zip archives of OBJ models). Found by
# hand: Debian's libzip-config.cmake fails unless the zipcmp/zipmerge/ziptool tools are installed.
find_path(LIBZIP_INCLUDE_DIR zip.h REQUIRED)
find_library(LIBZIP_LIBRARY zip REQUIRED)
beyond_module(scene DEPS beyond::core assimp::assimp ${OpenCV_LIBS} ${LIBZIP_LIBRARY})
target_include_directories(beyond_scene SYSTEM PUBLIC $<BUILD_INTERFACE:${LIBZIP_INCLUDE_DIR}>)
beyond_cgal(beyond_scene)

# The built-in name-pattern table is data (data/name_patterns.json), compiled in as a string.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/data/name_patterns.json)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/name_patterns.json BEYOND_NAME_PATTERNS_JSON)
configure_file(src/name_patterns_data.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/beyond_name_patterns_data.hpp @ONLY)
target_include_directories(beyond_scene PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
