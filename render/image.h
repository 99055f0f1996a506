// An 8-bit RGB image in memory, PNG files, and image sizes as the commands take them.
//
// Plain data, no OpenCV type, so app/ and bench/ can hold frames without the OpenCV headers.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace brhpo::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // (height * width * 3), row-major, row 0 = top, R G B per pixel

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, 0) {}

  bool empty() const { return width == 0 || height == 0; }
  // The pixel at column x, row y (0-based, y down). No bounds check beyond an assert.
  std::array<uint8_t, 3> Pixel(int x, int y) const;
  void SetPixel(int x, int y, std::array<uint8_t, 3> value);
};

// Writes a PNG atomically (write then rename). Throws brhpo::Error naming the file when the
// image is empty or the file cannot be written.
void WritePng(const Image& image, const std::string& path);
// Reads a PNG (or any format OpenCV reads) as RGB. Throws brhpo::Error naming the file.
Image ReadImage(const std::string& path);

// The largest side of a picture SceneRenderer draws, px.
inline constexpr int kMaxImageSide = 8192;
// The smallest side ParseImageSize takes: nothing readable (a caption, a plot's axes) fits in
// less.
inline constexpr int kMinImageSide = 16;
// "640x480" (or "640X480") -> *width, *height, each in kMinImageSide..kMaxImageSide (the
// --size flags). Throws brhpo::Error naming `option` otherwise:
// "--size: expected WIDTHxHEIGHT (16..8192), got '640'".
void ParseImageSize(const std::string& text, const std::string& option, int* width, int* height);

}  // namespace brhpo::render
