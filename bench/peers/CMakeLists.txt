# The ITK peers of bench_ops (in process) and of `fathom apply` (a whole process), built by
# scripts/bench-ops.sh and scripts/bench-commands.sh only (libinsighttoolkit5-dev is large and is
# not a dependency of fathom itself).
cmake_minimum_required(VERSION 3.25)
project(fathom_itk_peer C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKSmoothing ITKImageFilterBase ITKImageFeature
             ITKAnisotropicSmoothing ITKMathematicalMorphology ITKImageIntensity ITKImageGradient
             ITKIOImageBase ITKIONRRD ITKIOMeta ITKIONIFTI)
include(${ITK_USE_FILE})
add_executable(itk_ops itk_ops.cpp)
target_compile_options(itk_ops PRIVATE -O3 -march=native)
target_link_libraries(itk_ops PRIVATE ${ITK_LIBRARIES})
add_executable(itk_apply itk_apply.cpp)
target_compile_options(itk_apply PRIVATE -O3 -march=native)
target_link_libraries(itk_apply PRIVATE ${ITK_LIBRARIES})
