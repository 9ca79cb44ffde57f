// H.264 MP4 video through the ffmpeg program: rgb24 frames streamed to its standard input
// (rawvideo), encoded with libx264 as yuv420p, and the file renamed into place on success.
#pragma once

#include <sys/types.h>

#include <string>

namespace sage {

struct VideoSettings {
  int width = 640;  // even, as yuv420p needs
  int height = 480;
  double fps = 10.0;
  std::string ffmpeg = "ffmpeg";  // a name looked up on PATH, or a path
  int crf = 20;
  std::string preset = "veryfast";
};

// The full path of an executable program (a name is looked up on PATH); "" when there is none.
std::string FindProgram(const std::string& name);

class FfmpegVideoWriter {
 public:
  // Starts ffmpeg; throws RecordingError when the settings are unusable or ffmpeg is missing.
  FfmpegVideoWriter(const std::string& mp4_path, const VideoSettings& settings);
  // Without Finish: stops ffmpeg and removes the partial file.
  ~FfmpegVideoWriter();
  FfmpegVideoWriter(const FfmpegVideoWriter&) = delete;
  FfmpegVideoWriter& operator=(const FfmpegVideoWriter&) = delete;

  // One frame of 3 * width * height bytes, top row first.
  void WriteFrame(const unsigned char* rgb);
  // Ends the stream, waits for ffmpeg, checks that it exited 0 and moves the video into place.
  void Finish();

  int frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void FailWithLog(const std::string& what);
  int Wait();  // the exit status; -1 when killed by a signal
  void RemoveTemporaries() noexcept;

  std::string path_;
  std::string partial_path_;
  std::string log_path_;
  VideoSettings settings_;
  int socket_ = -1;  // our end of the stream to ffmpeg's standard input
  pid_t pid_ = -1;
  int frames_ = 0;
};

}  // namespace sage
