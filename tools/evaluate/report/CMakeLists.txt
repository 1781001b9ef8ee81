# docs/results.md and its plots from a suite of runs. The plots are drawn with OpenCV's imgproc
# and written with libpng (Debian's libopencv-imgcodecs is not among the project's packages);
# without libpng the tool is built without its --plots option.
find_package(OpenCVCoreImgproc REQUIRED)
find_package(PNG)
if(PNG_FOUND)
  mmeloc_add_library(NAME evaluate_report
    SOURCES src/report.cpp src/plots.cpp
    PUBLIC_LINK mmeloc::evaluate_run
    PRIVATE_LINK OpenCV::imgproc PNG::PNG fmt::fmt)
  target_compile_definitions(mmeloc_evaluate_report PUBLIC MMELOC_EVALUATE_PLOTS=1)
else()
  message(STATUS "libpng not found: mmeloc-evaluate is built without --plots")
  mmeloc_add_library(NAME evaluate_report
    SOURCES src/report.cpp
    PUBLIC_LINK mmeloc::evaluate_run
    PRIVATE_LINK fmt::fmt)
endif()
