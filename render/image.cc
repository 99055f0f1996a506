#include "render/image.h"

#include <cassert>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>

#include "common/atomic_file.h"
#include "common/error.h"

namespace brhpo::render {

std::array<uint8_t, 3> Image::Pixel(int x, int y) const {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::SetPixel(int x, int y, std::array<uint8_t, 3> value) {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  rgb[i] = value[0];
  rgb[i + 1] = value[1];
  rgb[i + 2] = value[2];
}

void WritePng(const Image& image, const std::string& path) {
  if (image.empty()) throw Error(Location{path, 0, 0, ""}, "cannot write an empty image");
  // OpenCV wants BGR.
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".png", bgr, bytes)) {
    throw Error(Location{path, 0, 0, ""}, "PNG encoding failed");
  }
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Image ReadImage(const std::string& path) {
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw Error(Location{path, 0, 0, ""}, "cannot read the image");
  Image image(bgr.cols, bgr.rows);
  cv::Mat rgb(image.height, image.width, CV_8UC3, image.rgb.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return image;
}

void ParseImageSize(const std::string& text, const std::string& option, int* width, int* height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < kMinImageSide || h < kMinImageSide || w > kMaxImageSide || h > kMaxImageSide) {
    throw Error(Location{"", 0, 0, option},
                "expected WIDTHxHEIGHT (" + std::to_string(kMinImageSide) + ".." +
                    std::to_string(kMaxImageSide) + "), got '" + text + "'");
  }
  *width = w;
  *height = h;
}

}  // namespace brhpo::render
