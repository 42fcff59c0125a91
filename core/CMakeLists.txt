g2dp_library(core DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
if(TARGET g2dp_core AND NOT CMAKE_VERSION VERSION_LESS 3.20)
  get_target_property(core_type g2dp_core TYPE)
  if(core_type STREQUAL "STATIC_LIBRARY")
    target_compile_definitions(g2dp_core PRIVATE G2DP_GIT_REVISION="${G2DP_GIT_REVISION}"
                                                 G2DP_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
  endif()
endif()
