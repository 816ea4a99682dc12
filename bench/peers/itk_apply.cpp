// The ITK peer of `fathom apply` as a whole process: read a volume (any format ITK reads), run one
// filter on float voxels, write uncompressed (as fathom writes by default). Timed from outside,
// start to exit, by scripts/bench-commands.sh.
// Usage: itk_apply IN OUT copy | gaussian SIGMA | median RADIUS | diffusion ITERATIONS CONDUCTANCE
#include <itkGradientAnisotropicDiffusionImageFilter.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkMedianImageFilter.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <cstdlib>
#include <iostream>
#include <string>

using Image = itk::Image<float, 3>;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: itk_apply IN OUT copy | gaussian SIGMA | median RADIUS | diffusion ITERATIONS CONDUCTANCE\n";
    return 2;
  }
  const std::string operation = argv[3];
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetFileName(argv[1]);
  Image::Pointer output;
  auto run = [&](auto filter) {
    filter->SetInput(reader->GetOutput());
    filter->Update();
    output = filter->GetOutput();
  };
  if (operation == "copy") {
    reader->Update();
    output = reader->GetOutput();
  } else if (operation == "gaussian" && argc > 4) {
    auto filter = itk::SmoothingRecursiveGaussianImageFilter<Image, Image>::New();
    filter->SetSigma(std::atof(argv[4]));
    run(filter);
  } else if (operation == "median" && argc > 4) {
    auto filter = itk::MedianImageFilter<Image, Image>::New();
    filter->SetRadius(std::atoi(argv[4]));
    run(filter);
  } else if (operation == "diffusion" && argc > 5) {
    auto filter = itk::GradientAnisotropicDiffusionImageFilter<Image, Image>::New();
    filter->SetNumberOfIterations(std::atoi(argv[4]));
    filter->SetTimeStep(0.0625);  // ITK's stable step in 3D
    filter->SetConductanceParameter(std::atof(argv[5]));
    run(filter);
  } else {
    std::cerr << "itk_apply: unknown operation " << operation << "\n";
    return 2;
  }
  auto writer = itk::ImageFileWriter<Image>::New();
  writer->SetFileName(argv[2]);
  writer->SetInput(output);
  writer->SetUseCompression(false);
  writer->Update();
  return 0;
}
