// ITK peers of fathom's operations on a 256³ float volume (uniform noise in [0, 1000)), with ITK's
// zero-flux Neumann boundaries (= fathom's clamp to edge). Prints one JSON object {case: seconds}
// (best of a few runs). Usage: itk_ops [threads] [edge] [--slow] (--slow adds median radius 2).
#include <itkGradientAnisotropicDiffusionImageFilter.h>
#include <itkGradientMagnitudeImageFilter.h>
#include <itkGrayscaleDilateImageFilter.h>
#include <itkFlatStructuringElement.h>
#include <itkImage.h>
#include <itkIntensityWindowingImageFilter.h>
#include <itkLaplacianImageFilter.h>
#include <itkMeanImageFilter.h>
#include <itkMedianImageFilter.h>
#include <itkMultiThreaderBase.h>
#include <itkDiscreteGaussianImageFilter.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

using Image = itk::Image<float, 3>;

template <class Filter>
double timeFilter(Image::Pointer input, std::function<void(Filter*)> configure, int repeats) {
  double best = 1e30;
  for (int run = 0; run < repeats; ++run) {
    auto filter = Filter::New();
    filter->SetInput(input);
    configure(filter.GetPointer());
    auto start = std::chrono::steady_clock::now();
    filter->Update();
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, seconds);
  }
  return best;
}

int main(int argc, char** argv) {
  int threads = argc > 1 ? std::atoi(argv[1]) : 0;
  long edge = argc > 2 ? std::atol(argv[2]) : 256;
  bool slow = argc > 3 && std::strcmp(argv[3], "--slow") == 0;
  if (threads > 0) itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  auto image = Image::New();
  Image::RegionType region;
  region.SetSize({{size_t(edge), size_t(edge), size_t(edge)}});
  image->SetRegions(region);
  image->Allocate();
  std::mt19937 generator(42);
  std::uniform_real_distribution<float> distribution(0.0f, 1000.0f);
  float* values = image->GetBufferPointer();
  for (long index = 0; index < edge * edge * edge; ++index) values[index] = distribution(generator);

  std::vector<std::pair<std::string, double>> results;
  results.emplace_back("window", timeFilter<itk::IntensityWindowingImageFilter<Image, Image>>(image, [](auto* f) {
    f->SetWindowMinimum(200); f->SetWindowMaximum(700); f->SetOutputMinimum(0); f->SetOutputMaximum(1000);
  }, 3));
  results.emplace_back("gaussian_sigma1.5", timeFilter<itk::SmoothingRecursiveGaussianImageFilter<Image, Image>>(
                                               image, [](auto* f) { f->SetSigma(1.5); }, 3));
  results.emplace_back("discrete_gaussian_sigma1.5", timeFilter<itk::DiscreteGaussianImageFilter<Image, Image>>(image, [](auto* f) {
    f->SetVariance(2.25); f->SetMaximumKernelWidth(64); f->SetUseImageSpacing(false);
  }, 3));
  results.emplace_back("mean_3", timeFilter<itk::MeanImageFilter<Image, Image>>(image, [](auto* f) {
    f->SetRadius(1);
  }, 2));
  results.emplace_back("median_3", timeFilter<itk::MedianImageFilter<Image, Image>>(image, [](auto* f) {
    f->SetRadius(1);
  }, 1));
  if (slow)
    results.emplace_back("median_5", timeFilter<itk::MedianImageFilter<Image, Image>>(image, [](auto* f) {
      f->SetRadius(2);
    }, 1));
  results.emplace_back("laplacian", timeFilter<itk::LaplacianImageFilter<Image, Image>>(image, [](auto* f) {
    f->SetUseImageSpacing(false);
  }, 3));
  results.emplace_back("gradient_magnitude", timeFilter<itk::GradientMagnitudeImageFilter<Image, Image>>(image, [](auto*) {}, 3));
  results.emplace_back("diffusion_5", timeFilter<itk::GradientAnisotropicDiffusionImageFilter<Image, Image>>(image, [](auto* f) {
    f->SetNumberOfIterations(5); f->SetTimeStep(0.0625); f->SetConductanceParameter(1.0);
  }, 1));
  using Kernel = itk::FlatStructuringElement<3>;
  Kernel::RadiusType radius;
  radius.Fill(1);
  Kernel box = Kernel::Box(radius);
  results.emplace_back("dilate_3", timeFilter<itk::GrayscaleDilateImageFilter<Image, Image, Kernel>>(image, [&](auto* f) {
    f->SetKernel(box);
  }, 2));

  std::cout << "{";
  for (size_t index = 0; index < results.size(); ++index)
    std::cout << (index ? ", " : "") << "\"" << results[index].first << "\": " << results[index].second;
  std::cout << "}\n";
}
