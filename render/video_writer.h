// Video files from rendered frames (OpenCV's FFmpeg backend).
//
// .mp4: H.264 ('avc1', via libx264) where the backend has it, MPEG-4 part 2 ('mp4v')
// otherwise; .avi: Motion-JPEG ('MJPG'). Frames go to "<path>.part.<ext>" and are renamed to
// path by Close(), so a killed render never leaves a truncated file under the final name.
#pragma once

#include <memory>
#include <string>

#include "render/image.h"

namespace brhpo::render {

class VideoWriter {
 public:
  // Opens a width x height video at fps frames per second. Throws brhpo::Error naming the file
  // on an unknown extension, a bad size or fps, or when no codec opens.
  VideoWriter(const std::string& path, int width, int height, double fps);
  // Closes (and renames) if still open; errors there are logged, not thrown.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Appends a frame. Throws brhpo::Error when its size differs from the video's.
  void Write(const Image& frame);
  // Finishes the file, checks that every frame reached it (a full disk shows only as a short
  // file), and moves it to its final name. Throws brhpo::Error, and removes the partial file,
  // on failure.
  void Close();

  const std::string& path() const { return path_; }
  // The fourcc in use: "avc1", "mp4v" or "MJPG".
  const std::string& codec() const { return codec_; }
  int frames_written() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::string temp_path_;
  std::string codec_;
  int width_ = 0;
  int height_ = 0;
  int frames_ = 0;
};

}  // namespace brhpo::render
