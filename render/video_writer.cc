#include "render/video_writer.h"

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/log.h"
#include "common/text.h"

namespace brhpo::render {

struct VideoWriter::Impl {
  cv::VideoWriter writer;  // used by the encoder thread only while it runs
  cv::Mat bgr;             // (height x width) conversion buffer, reused

  // ---- Background encoding: frames wait in slots, encoded in the order written.
  static constexpr int kSlots = 2;  // one being encoded, one being filled
  std::thread worker;
  std::mutex mutex;
  std::condition_variable changed;
  std::array<Image, kSlots> slots;
  std::deque<int> queued;       // slots holding frames to encode, oldest first
  std::vector<int> free_slots;  // slots the caller may fill
  bool closing = false;         // no more frames will come
  std::string error;            // the first encoder failure, "" if none

  void Encode(const Image& frame) {
    const cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    writer.write(bgr);
  }

  // The encoder thread: takes the oldest queued frame, encodes it, frees its slot.
  void Run() {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      changed.wait(lock, [&] { return !queued.empty() || closing; });
      if (queued.empty()) return;  // closing, and every frame encoded
      const int slot = queued.front();
      queued.pop_front();
      lock.unlock();
      std::string failure;
      try {
        Encode(slots[static_cast<size_t>(slot)]);
      } catch (const std::exception& e) {
        failure = e.what();
      }
      lock.lock();
      if (!failure.empty() && error.empty()) error = "encoding failed: " + failure;
      free_slots.push_back(slot);
      changed.notify_all();
    }
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps,
                         bool background)
    : impl_(std::make_unique<Impl>()),
      path_(path),
      width_(width),
      height_(height),
      background_(background) {
  const Location where{path, 0, 0, ""};
  if (width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0) {
    throw Error(where, "video size must be even and at least 2x2, got " + std::to_string(width) +
                           "x" + std::to_string(height));
  }
  if (!(fps > 0.0 && fps <= kMaxFps)) {
    throw Error(where, "fps must be in (0, " + FormatNumber(kMaxFps) + "]");
  }
  const std::filesystem::path p(path);
  const std::string ext = p.extension().string();
  std::vector<std::string> codecs;
  if (ext == ".mp4") {
    codecs = {"avc1", "mp4v"};
  } else if (ext == ".avi") {
    codecs = {"MJPG"};
  } else {
    throw Error(where, "unknown video extension '" + ext + "' (expected .mp4 or .avi)");
  }
  if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path())) {
    throw Error(where, "folder '" + p.parent_path().string() + "' does not exist");
  }
  temp_path_ = (p.parent_path() / (p.stem().string() + ".part" + ext)).string();
  for (const std::string& c : codecs) {
    const int fourcc = cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]);
    if (impl_->writer.open(temp_path_, cv::CAP_FFMPEG, fourcc, fps, cv::Size(width, height))) {
      codec_ = c;
      break;
    }
  }
  if (codec_.empty()) {
    std::remove(temp_path_.c_str());
    std::string tried;
    for (const std::string& c : codecs) tried += (tried.empty() ? "" : ", ") + c;
    throw Error(where,
                "OpenCV's FFmpeg backend could not open a video writer (tried " + tried + ")");
  }
  if (background_) {
    for (int i = 0; i < Impl::kSlots; ++i) {
      impl_->slots[static_cast<size_t>(i)] = Image(width, height);
      impl_->free_slots.push_back(i);
    }
    impl_->worker = std::thread([impl = impl_.get()] { impl->Run(); });
  }
}

VideoWriter::~VideoWriter() {
  if (!impl_ || (!impl_->writer.isOpened() && !impl_->worker.joinable())) return;
  try {
    Close();
  } catch (const Error& e) {
    LogError(e.what());
  }
}

void VideoWriter::Write(const Image& frame) {
  if (!impl_->writer.isOpened()) throw Error(Location{path_, 0, 0, ""}, "video already closed");
  if (frame.width != width_ || frame.height != height_) {
    throw Error(Location{path_, 0, 0, ""},
                "frame is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                    ", the video " + std::to_string(width_) + "x" + std::to_string(height_));
  }
  if (!background_) {
    impl_->Encode(frame);
    ++frames_;
    return;
  }
  // Wait for a free slot, fill it outside the lock, queue it.
  Impl& r = *impl_;
  int slot = -1;
  {
    std::unique_lock<std::mutex> lock(r.mutex);
    r.changed.wait(lock, [&] { return !r.free_slots.empty() || !r.error.empty(); });
    if (!r.error.empty()) throw Error(Location{path_, 0, 0, ""}, r.error);
    slot = r.free_slots.back();
    r.free_slots.pop_back();
  }
  std::copy(frame.rgb.begin(), frame.rgb.end(), r.slots[static_cast<size_t>(slot)].rgb.begin());
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    r.queued.push_back(slot);
  }
  r.changed.notify_all();
  ++frames_;
}

namespace {

// Frames in a finished video file as its container records them; -1 if it does not open.
int FramesInFile(const std::string& path) {
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) return -1;
  return static_cast<int>(capture.get(cv::CAP_PROP_FRAME_COUNT));
}

}  // namespace

void VideoWriter::Close() {
  Impl& r = *impl_;
  if (r.worker.joinable()) {
    {
      std::lock_guard<std::mutex> lock(r.mutex);
      r.closing = true;
    }
    r.changed.notify_all();
    r.worker.join();
  }
  if (!r.writer.isOpened()) return;
  r.writer.release();
  if (!r.error.empty()) {
    std::remove(temp_path_.c_str());
    throw Error(Location{path_, 0, 0, ""}, r.error);
  }
  // OpenCV's writer reports no write errors: a full disk (ENOSPC) or a file-size limit (EFBIG)
  // shows only as a short or unreadable file. Count what reached the file before naming it.
  if (frames_ > 0) {
    const int in_file = FramesInFile(temp_path_);
    if (in_file != frames_) {
      std::remove(temp_path_.c_str());
      throw Error(Location{path_, 0, 0, ""},
                  "the video could not be written completely (" +
                      (in_file < 0 ? std::string("the file is unreadable")
                                   : std::to_string(in_file) + " of " + std::to_string(frames_) +
                                         " frames in the file") +
                      "); is the disk full? Nothing was left under this name or " + temp_path_);
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) {
    throw Error(Location{path_, 0, 0, ""},
                "cannot move the finished video from " + temp_path_ + ": " + ec.message());
  }
}

}  // namespace brhpo::render
