g2dp_library(core DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
             ${CMAKE_DL_LIBS})
# Only provenance.cc sees the revision, so a new commit recompiles one file, not the whole core.
set_source_files_properties(provenance.cc PROPERTIES COMPILE_DEFINITIONS
    "G2DP_GIT_REVISION=\"${G2DP_GIT_REVISION}\";G2DP_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
