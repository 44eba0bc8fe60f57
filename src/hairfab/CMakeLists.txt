# Layers in dependency order (DESIGN.md): a layer links only the ones above it.
add_library(hairfab_testing INTERFACE)
add_library(hairfab::testing ALIAS hairfab_testing)
target_include_directories(hairfab_testing INTERFACE "${PROJECT_SOURCE_DIR}/src")

hairfab_add_layer(util PUBLIC_DEPS Threads::Threads TBB::tbb nlohmann_json::nlohmann_json)
hairfab_add_layer(core PUBLIC_DEPS hairfab::util Eigen3::Eigen)
hairfab_add_layer(io PUBLIC_DEPS hairfab::core PRIVATE_DEPS PkgConfig::LIB3MF ${OpenCV_LIBS}
                  TEST_DEPS ${OpenCV_LIBS})
target_include_directories(hairfab_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Head models, the one point index (nanoflann, header-only: PUBLIC), the one
# triangle BVH (TriangleBvh, under MeshDistance), ray casting and the Embree
# device.
hairfab_add_layer(spatial PUBLIC_DEPS hairfab::core nanoflann::nanoflann PRIVATE_DEPS embree)
hairfab_add_layer(strands PUBLIC_DEPS hairfab::spatial TEST_DEPS hairfab::io)
# Mesh processing: repair, remesh, union, wrap (CGAL), printability, screened
# Poisson (Open3D: printable's Chen et al. and mvs's template).
# The tests compare with CGAL directly (self-intersections, alpha shapes), so
# they get CGAL's flags (-frounding-math) too.
hairfab_add_layer(geometry PUBLIC_DEPS hairfab::spatial PRIVATE_DEPS CGAL::CGAL Open3D::Open3D
                  TEST_DEPS CGAL::CGAL)
# 2D orientation fields (structure tensor; later the oriented filter bank
# and pyramid of multi-view stereo), on OpenCV's filters.
hairfab_add_layer(orient PUBLIC_DEPS hairfab::core PRIVATE_DEPS ${OpenCV_LIBS} TEST_DEPS hairfab::io)
target_include_directories(hairfab_orient SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
hairfab_add_layer(render PUBLIC_DEPS hairfab::strands PRIVATE_DEPS hairfab::io embree)
hairfab_add_layer(printable PUBLIC_DEPS hairfab::geometry hairfab::strands
                  PRIVATE_DEPS CGAL::CGAL OpenVDB::openvdb
                  TEST_DEPS hairfab::io CGAL::CGAL)
# Stylization (Echevarria et al. 2014): the 2D filter and the mesh side
# (surface tracing, printability and ray casting from geometry/spatial; the
# previews from render).
hairfab_add_layer(stylize PUBLIC_DEPS hairfab::orient hairfab::geometry PRIVATE_DEPS hairfab::render ${OpenCV_LIBS})
target_include_directories(hairfab_stylize SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Multi-view hair capture (Luo et al. 2012, docs/mvs.md): plane-sweep depth on
# orientation fields, guided-filter aggregation (OpenCV ximgproc),
# alpha-expansion (max-flow), fusion and the Poisson template (geometry).
hairfab_add_layer(mvs PUBLIC_DEPS hairfab::orient hairfab::geometry hairfab::strands
                  PRIVATE_DEPS hairfab::io ${OpenCV_LIBS} PkgConfig::MAXFLOW
                  TEST_DEPS hairfab::io hairfab::render)
target_include_directories(hairfab_mvs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Appearance estimation (Bonneel et al. 2009, issue 13): the Lab colour
# feature, the exact earth mover's distance and nearest-neighbour search,
# on the renderer. Every .cpp of appearance/ is built (the layer's glob).
# OpenCV is private (the photo side); the tests compare ours with cv::EMD
# and cv::erode.
hairfab_add_layer(appearance PUBLIC_DEPS hairfab::render hairfab::strands hairfab::core hairfab::util
                  PRIVATE_DEPS hairfab::io ${OpenCV_LIBS} TEST_DEPS ${OpenCV_LIBS})
target_include_directories(hairfab_appearance SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
if(TARGET appearance_test)
  target_include_directories(appearance_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()

# The layer order of docs/architecture.md holds: no file includes a layer
# above its own (and the checker itself is shown to catch a violation).
if(HAIRFAB_BUILD_TESTS)
  add_test(NAME layers COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/check_layers.py ${PROJECT_SOURCE_DIR})
  add_test(NAME layers_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/check_layers.py --self-test
           ${PROJECT_SOURCE_DIR})
endif()
