#pragma once

// PNG files (written atomically) and MP4 video through OpenCV. The video is H.264 ('avc1')
// through OpenCV's FFmpeg backend when that encoder is available, else MPEG-4 Part 2 ('mp4v') in
// the same .mp4 container; it is written under a temporary name and renamed when complete.

#include "render/renderer.h"

#include <memory>
#include <string>

namespace protoplan::app {

/// Encodes `image` as PNG into `path` atomically; returns an error text or empty.
std::string writePng(const std::string& path, const Image& image);
/// The same at `root`/`relative`, never through a symbolic link below `root` (sdk::writeFileInside).
std::string writePngInside(const std::string& root, const std::string& relative, const Image& image);
/// PNG bytes of an image (for embedding in a report).
std::string encodePng(const Image& image);
/// Reads a PNG (or any format OpenCV reads); false when it cannot.
bool readImage(const std::string& path, Image& out);

class VideoWriter {
public:
    /// Opens `path` (.mp4) for frames of the given size; on failure `error()` says why.
    VideoWriter(const std::string& path, int width, int height, double fps);
    ~VideoWriter();
    bool ok() const { return error_.empty(); }
    const std::string& error() const { return error_; }
    /// The codec in use: "h264 (avc1)" or "mpeg-4 part 2 (mp4v)".
    const std::string& codec() const { return codec_; }
    void write(const Image& frame);
    /// Finishes the file and moves it into place; returns an error text or empty.
    std::string close();
    int frames() const { return frames_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::string path_, tmpDir_, tmp_, error_, codec_;
    int frames_ = 0;
};

}  // namespace protoplan::app
