# The installable package: `cmake --install` to a scratch prefix, then a program outside the tree built with
# find_package(MotionWave COMPONENTS motion laban) reads a BVH; its link line has no SQLite, FLANN or Ceres.
set(MW_CONSUMER_FLAGS "")
if(MW_SANITIZE)
  set(MW_CONSUMER_FLAGS "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
add_test(NAME install.consumer_reads_a_bvh
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_BINARY_DIR}/test-tmp/install ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${MW_CONSUMER_FLAGS}")
set_tests_properties(install.consumer_reads_a_bvh PROPERTIES
  PASS_REGULAR_EXPRESSION "[0-9]+ joints, [0-9]+ frames at [0-9.]+ fps.*Labanotation symbols" TIMEOUT 600)
