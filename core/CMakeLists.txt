g2dp_library(core DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
             ${CMAKE_DL_LIBS})
# Only provenance.cc includes the revision header, so a new commit recompiles one file.
add_dependencies(g2dp_core g2dp_git_revision)
target_include_directories(g2dp_core PRIVATE ${G2DP_GENERATED_DIR})
set_source_files_properties(provenance.cc PROPERTIES COMPILE_DEFINITIONS
    "G2DP_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
