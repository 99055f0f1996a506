// Video files from rendered frames (OpenCV's FFmpeg backend).
//
// .mp4: H.264 ('avc1', via libx264) where the backend has it, MPEG-4 part 2 ('mp4v')
// otherwise; .avi: Motion-JPEG ('MJPG'). Frames go to "<path>.part.<ext>" and are renamed to
// path by Close(), so a killed render never leaves a truncated file under the final name.
//
// By default frames are converted and encoded on a background thread: Write() copies the frame
// into one of two slots and returns, so the caller renders frame i + 1 while frame i is
// encoded. Frames are encoded in the order written, so the file is the same, byte for byte, as
// with encoding in the caller's thread (`background = false`). An encoder error is reported by
// the next Write() or by Close().
#pragma once

#include <memory>
#include <string>

#include "render/image.h"

namespace brhpo::render {

// The frame rates VideoWriter takes: (0, kMaxFps] frames per second.
inline constexpr double kMaxFps = 1000.0;

class VideoWriter {
 public:
  // Opens a width x height video at fps frames per second. Throws brhpo::Error naming the file
  // on an unknown extension, a bad size or fps, or when no codec opens.
  VideoWriter(const std::string& path, int width, int height, double fps, bool background = true);
  // Closes (and renames) if still open; errors there are logged, not thrown.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Appends a frame (a copy is taken; `frame` may be reused at once). Throws brhpo::Error when
  // its size differs from the video's, or when encoding an earlier frame failed.
  void Write(const Image& frame);
  // Encodes the frames still queued, finishes the file, checks that every frame reached it (a
  // full disk shows only as a short file), and moves it to its final name. Throws
  // brhpo::Error, and removes the partial file, on failure.
  void Close();

  const std::string& path() const { return path_; }
  // The fourcc in use: "avc1", "mp4v" or "MJPG".
  const std::string& codec() const { return codec_; }
  int frames_written() const { return frames_; }
  bool background() const { return background_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::string temp_path_;
  std::string codec_;
  int width_ = 0;
  int height_ = 0;
  int frames_ = 0;
  bool background_ = true;
};

}  // namespace brhpo::render
