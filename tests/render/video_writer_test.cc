// Videos written by VideoWriter, reopened with OpenCV: frame count, size, content.
#include "render/video_writer.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/videoio.hpp>
#include <random>

#include "common/error.h"
#include "render/scene_renderer.h"
#include "render/trajectory_video.h"
#include "tests/render/test_scenes.h"

namespace brhpo::render {
namespace {

std::string TempPath(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("brhpo_render_video_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

Image Solid(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  Image image(w, h);
  for (size_t i = 0; i < image.rgb.size(); i += 3) {
    image.rgb[i] = r;
    image.rgb[i + 1] = g;
    image.rgb[i + 2] = b;
  }
  return image;
}

void ExpectVideo(const std::string& path, int frames, int w, int h) {
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened()) << path;
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), w);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)), h);
  int count = 0;
  cv::Mat frame;
  cv::Mat first;
  while (cap.read(frame)) {
    if (count == 0) first = frame.clone();
    ++count;
  }
  EXPECT_EQ(count, frames) << path;
  ASSERT_FALSE(first.empty());
  // The first frame was solid red (RGB); OpenCV decodes BGR.
  const cv::Vec3b c = first.at<cv::Vec3b>(h / 2, w / 2);
  EXPECT_GT(c[2], 180);
  EXPECT_LT(c[0], 70);
}

void ExpectFrames(const std::string& path, int frames) {
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened()) << path;
  int count = 0;
  cv::Mat frame;
  while (cap.read(frame)) ++count;
  EXPECT_EQ(count, frames) << path;
}

TEST(VideoWriter, Mp4HasTheFramesAndSizeWritten) {
  const std::string path = TempPath("solid.mp4");
  {
    VideoWriter video(path, 160, 120, 30.0);
    EXPECT_TRUE(video.codec() == "avc1" || video.codec() == "mp4v") << video.codec();
    for (int i = 0; i < 12; ++i) {
      video.Write(i == 0 ? Solid(160, 120, 230, 20, 20) : Solid(160, 120, 20, 20, 8 * i));
    }
    EXPECT_EQ(video.frames_written(), 12);
    video.Close();
  }
  ExpectVideo(path, 12, 160, 120);
  // Nothing left under the temporary name.
  EXPECT_FALSE(std::filesystem::exists(TempPath("solid.part.mp4")));
}

// Encoding on the background thread writes the same file, byte for byte, as encoding in the
// caller's thread; the frame handed to Write() may be changed at once.
TEST(VideoWriter, BackgroundEncodingWritesTheSameFile) {
  auto write = [](const std::string& path, bool background) {
    VideoWriter video(path, 160, 120, 30.0, background);
    EXPECT_EQ(video.background(), background);
    Image frame(160, 120);
    for (int i = 0; i < 30; ++i) {
      for (size_t k = 0; k < frame.rgb.size(); ++k) {
        frame.rgb[k] = static_cast<uint8_t>((k / 3 + 7 * i) % 251);
      }
      video.Write(frame);  // then overwritten by the next iteration at once
    }
    video.Close();
  };
  const std::string inline_path = TempPath("inline.mp4");
  const std::string background_path = TempPath("background.mp4");
  write(inline_path, false);
  write(background_path, true);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string a = bytes(inline_path), b = bytes(background_path);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << a.size() << " vs " << b.size() << " bytes";
  ExpectFrames(background_path, 30);
}

TEST(VideoWriter, AviUsesMotionJpeg) {
  const std::string path = TempPath("solid.avi");
  {
    VideoWriter video(path, 96, 64, 10.0);
    EXPECT_EQ(video.codec(), "MJPG");
    video.Write(Solid(96, 64, 230, 20, 20));
    for (int i = 0; i < 4; ++i) video.Write(Solid(96, 64, 0, 0, 0));
  }  // the destructor closes
  ExpectVideo(path, 5, 96, 64);
}

TEST(VideoWriter, RefusesBadExtensionsSizesAndFrames) {
  EXPECT_THROW(VideoWriter(TempPath("x.gif"), 64, 64, 30.0), Error);
  EXPECT_THROW(VideoWriter(TempPath("x.mp4"), 63, 64, 30.0), Error);
  EXPECT_THROW(VideoWriter(TempPath("x.mp4"), 64, 64, 0.0), Error);
  EXPECT_THROW(VideoWriter("/nonexistent-folder/x.mp4", 64, 64, 30.0), Error);
  VideoWriter video(TempPath("wrong.mp4"), 64, 64, 30.0);
  EXPECT_THROW(video.Write(Solid(32, 32, 0, 0, 0)), Error);
}

// A full disk, simulated by a file-size limit (writes fail with EFBIG, as with ENOSPC): Close()
// says so, leaves no file under either name, and the same video succeeds once there is room.
TEST(VideoWriter, AFullDiskIsReportedAndLeavesNoFile) {
  std::signal(SIGXFSZ, SIG_IGN);  // as `brhpo` does: failed writes return EFBIG
  const std::string path = TempPath("full.mp4");
  const std::string part = TempPath("full.part.mp4");
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<Image> frames;
  for (int i = 0; i < 40; ++i) {
    Image noise(320, 240);  // noise does not compress: 40 frames are far above the limit
    for (uint8_t& v : noise.rgb) v = static_cast<uint8_t>(byte(rng));
    frames.push_back(std::move(noise));
  }
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  std::string message;
  {
    VideoWriter video(path, 320, 240, 30.0);
    rlimit small = old;
    small.rlim_cur = 64 * 1024;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    for (const Image& f : frames) video.Write(f);
    try {
      video.Close();
    } catch (const Error& e) {
      message = e.what();
    }
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
  }
  EXPECT_NE(message.find("full.mp4"), std::string::npos) << message;
  EXPECT_NE(message.find("disk full"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(part));
  // Room again: the same frames make a complete file.
  {
    VideoWriter video(path, 320, 240, 30.0);
    for (const Image& f : frames) video.Write(f);
    video.Close();
  }
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 40);
}

TEST(TrajectoryVideo, ReplaysEveryStepAndMovesRecordedVisuals) {
  RenderOptions options;
  options.width = 160;
  options.height = 120;
  SceneRenderer renderer(options);
  Scene base = testing::WallScene();
  SceneVisual robot;
  robot.name = "robot";
  robot.kind = ShapeKind::kSphere;
  robot.radius = 0.5f;
  robot.rgba = Eigen::Vector4f(0.1f, 0.9f, 0.9f, 1);
  base.visuals.push_back(robot);

  Trajectory t;
  t.task = "Hand";
  t.goal_dim = 2;
  t.desired_goal = Eigen::Vector2f(-3, 3);
  t.visual_names = {"robot"};
  for (int i = 0; i <= 9; ++i) {
    t.achieved.push_back(Eigen::Vector2f(-4.0f + i, -2.0f));
    t.poses.push_back({-4.0f + i, -2.0f, 0.5f, 1, 0, 0, 0});
  }
  ReplayOptions replay;
  replay.frame_stride = 2;
  EXPECT_EQ(ReplayFrameCount({t, t}, replay), 2 * 6);  // steps 0 2 4 6 8 and 9

  // The recorded pose moves the sphere: at the last step it is at (5, -2).
  const Image last = RenderTrajectoryFrame(renderer, base, t, -1, replay);
  const Camera camera = MakeCamera(CameraKind::kTop, base, 160, 120);
  Eigen::Vector2f px;
  ASSERT_TRUE(camera.Project({5.0f, -1.7f, 1.0f}, 160, 120, &px));
  const auto c = last.Pixel(static_cast<int>(px.x()), static_cast<int>(px.y()));
  EXPECT_GT(c[1], 2 * c[0]) << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);

  const std::string path = TempPath("replay.mp4");
  int calls = 0;
  {
    VideoWriter video(path, 160, 120, 20.0);
    EXPECT_EQ(WriteTrajectoryVideo(renderer, base, {t, t}, replay, &video,
                                   [&](int done, int total) {
                                     ++calls;
                                     EXPECT_EQ(total, 12);
                                     EXPECT_EQ(done, calls);
                                   }),
              12);
    video.Close();
  }
  EXPECT_EQ(calls, 12);
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  int count = 0;
  cv::Mat frame;
  while (cap.read(frame)) ++count;
  EXPECT_EQ(count, 12);

  // A trajectory naming a visual the scene lacks is refused.
  t.visual_names = {"ghost"};
  EXPECT_THROW(RenderTrajectoryFrame(renderer, base, t, 0, replay), Error);
}

}  // namespace
}  // namespace brhpo::render
