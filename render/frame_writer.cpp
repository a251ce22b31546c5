// Frames: vtkWindowToImageFilter readback, vtkPNGWriter/Reader, atomic rename.
#include "render/frame_writer.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace propice {
namespace {

// VTK images have their first row at the bottom; Image has it at the top.
Image fromVtk(vtkImageData* data) {
  int dims[3];
  data->GetDimensions(dims);
  Image image;
  image.width = dims[0];
  image.height = dims[1];
  image.rgb.resize(static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) * 3);
  auto* scalars = vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetScalars());
  if (!scalars) throw std::runtime_error("image readback: expected 8-bit pixels");
  const int comps = scalars->GetNumberOfComponents();
  const std::uint8_t* src = scalars->GetPointer(0);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* row = src + static_cast<std::size_t>(image.height - 1 - y) *
                                        static_cast<std::size_t>(dims[0]) *
                                        static_cast<std::size_t>(comps);
    std::uint8_t* dst =
        &image.rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(dims[0]) * 3];
    if (comps == 3) {
      std::memcpy(dst, row, static_cast<std::size_t>(dims[0]) * 3);
    } else {
      for (int x = 0; x < dims[0]; ++x) {
        const int c = std::min(comps, 3);
        for (int k = 0; k < 3; ++k)
          dst[3 * x + k] = row[static_cast<std::size_t>(x) * static_cast<std::size_t>(comps) +
                               static_cast<std::size_t>(k < c ? k : 0)];
      }
    }
  }
  return image;
}

void writeAtomically(vtkImageData* data, const std::string& path, int compressionLevel) {
  const std::filesystem::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(target.parent_path(), ec);
  }
  const std::string temp = path + ".tmp";
  vtkNew<vtkPNGWriter> writer;
  writer->SetCompressionLevel(compressionLevel);
  writer->SetInputData(data);
  writer->SetFileName(temp.c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(temp)) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw std::runtime_error("could not write PNG '" + path + "' (disk full or no permission?)");
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec)
    throw std::runtime_error("could not rename '" + temp + "' to '" + path + "': " + ec.message());
}

}  // namespace

struct FrameWriter::Impl {
  int compressionLevel = 1;
  vtkNew<vtkWindowToImageFilter> grab;
};

FrameWriter::FrameWriter(int compressionLevel) : impl_(std::make_unique<Impl>()) {
  impl_->compressionLevel = compressionLevel;
  impl_->grab->SetInputBufferTypeToRGB();
  impl_->grab->ReadFrontBufferOff();
  impl_->grab->ShouldRerenderOff();
}

FrameWriter::~FrameWriter() = default;

Image FrameWriter::capture(vtkRenderWindow* window) {
  impl_->grab->SetInput(window);
  impl_->grab->Modified();
  impl_->grab->Update();
  return fromVtk(impl_->grab->GetOutput());
}

Image FrameWriter::write(vtkRenderWindow* window, const std::string& path) {
  Image image = capture(window);
  writeAtomically(impl_->grab->GetOutput(), path, impl_->compressionLevel);
  return image;
}

void writePng(const Image& image, const std::string& path, int compressionLevel) {
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<std::uint8_t*>(data->GetScalarPointer());
  const std::size_t rowBytes = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    std::memcpy(dst + static_cast<std::size_t>(image.height - 1 - y) * rowBytes,
                &image.rgb[static_cast<std::size_t>(y) * rowBytes], rowBytes);
  writeAtomically(data, path, compressionLevel);
}

Image readPng(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("no such PNG: '" + path + "'");
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  if (reader->GetErrorCode() != 0) throw std::runtime_error("could not read PNG '" + path + "'");
  return fromVtk(reader->GetOutput());
}

ImageDifference compareImages(const Image& a, const Image& b, int tolerance) {
  ImageDifference d;
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size()) {
    d.differingFraction = 1;
    d.differingPixels = static_cast<std::size_t>(std::max(a.width * a.height, b.width * b.height));
    d.maxChannelDifference = 255;
    return d;
  }
  const std::size_t pixels = a.rgb.size() / 3;
  for (std::size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, std::abs(int(a.rgb[3 * p + k]) - int(b.rgb[3 * p + k])));
    d.maxChannelDifference = std::max(d.maxChannelDifference, worst);
    if (worst > tolerance) ++d.differingPixels;
  }
  d.differingFraction = pixels ? static_cast<double>(d.differingPixels) / pixels : 0.0;
  return d;
}

}  // namespace propice
