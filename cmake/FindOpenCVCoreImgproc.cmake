# FindOpenCVCoreImgproc: OpenCV's core and imgproc modules as imported targets, for systems (like
# the Debian image here) that ship the libraries and headers without an OpenCVConfig.cmake.
#
# Defines OpenCVCoreImgproc_FOUND, OpenCVCoreImgproc_INCLUDE_DIR and the targets
#   OpenCV::core     libopencv_core
#   OpenCV::imgproc  libopencv_imgproc (links OpenCV::core)
# An existing OpenCV::core / OpenCV::imgproc target (defined by another find module) is reused.

find_path(OpenCVCoreImgproc_INCLUDE_DIR opencv2/core.hpp
  PATH_SUFFIXES opencv4
  HINTS /usr/include /usr/local/include)
find_library(OpenCVCoreImgproc_CORE_LIBRARY NAMES opencv_core)
find_library(OpenCVCoreImgproc_IMGPROC_LIBRARY NAMES opencv_imgproc)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVCoreImgproc
  REQUIRED_VARS OpenCVCoreImgproc_INCLUDE_DIR OpenCVCoreImgproc_CORE_LIBRARY
                OpenCVCoreImgproc_IMGPROC_LIBRARY)

if(OpenCVCoreImgproc_FOUND)
  if(NOT TARGET OpenCV::core)
    add_library(OpenCV::core UNKNOWN IMPORTED)
    # SYSTEM: warnings inside OpenCV's headers are not ours to fix.
    set_target_properties(OpenCV::core PROPERTIES
      IMPORTED_LOCATION ${OpenCVCoreImgproc_CORE_LIBRARY}
      INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${OpenCVCoreImgproc_INCLUDE_DIR}
      INTERFACE_INCLUDE_DIRECTORIES ${OpenCVCoreImgproc_INCLUDE_DIR})
  endif()
  if(NOT TARGET OpenCV::imgproc)
    add_library(OpenCV::imgproc UNKNOWN IMPORTED)
    set_target_properties(OpenCV::imgproc PROPERTIES
      IMPORTED_LOCATION ${OpenCVCoreImgproc_IMGPROC_LIBRARY}
      INTERFACE_LINK_LIBRARIES OpenCV::core)
  endif()
endif()
mark_as_advanced(OpenCVCoreImgproc_INCLUDE_DIR OpenCVCoreImgproc_CORE_LIBRARY
                 OpenCVCoreImgproc_IMGPROC_LIBRARY)
