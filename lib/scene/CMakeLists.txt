find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
beyond_module(scene DEPS beyond::core assimp::assimp)
beyond_cgal(beyond_scene)
