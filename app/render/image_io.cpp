#include "render/image_io.h"

#include "protoplan/util/io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace protoplan::app {
namespace {

cv::Mat toBgr(const Image& image) {
    cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return bgr;
}

}  // namespace

std::string encodePng(const Image& image) {
    std::vector<uchar> buf;
    cv::imencode(".png", toBgr(image), buf, {cv::IMWRITE_PNG_COMPRESSION, 1});
    return std::string(buf.begin(), buf.end());
}

std::string writePng(const std::string& path, const Image& image) { return sdk::writeFileAtomically(path, encodePng(image)); }

std::string writePngInside(const std::string& root, const std::string& relative, const Image& image) {
    return sdk::writeFileInside(root, relative, encodePng(image));
}

bool readImage(const std::string& path, Image& out) {
    const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty()) return false;
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    out.width = rgb.cols;
    out.height = rgb.rows;
    out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
    return true;
}

struct VideoWriter::Impl {
    cv::VideoWriter writer;
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()), path_(path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path parent = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
    fs::create_directories(parent, ec);
    // OpenCV opens the file by name and follows links: it writes into a folder of its own that
    // mkdtemp has just made (mode 0700; nothing can be planted in it), renamed out when done.
    std::string dir = (parent / ("." + fs::path(path).filename().string() + ".tmp-XXXXXX")).string();
    if (!::mkdtemp(dir.data())) {
        error_ = "cannot create a temporary folder beside " + path + ": " + std::strerror(errno);
        return;
    }
    tmpDir_ = dir;
    tmp_ = (fs::path(dir) / fs::path(path).filename()).string();
    const cv::Size size(width, height);
    for (const auto& [fourcc, name] : {std::pair{cv::VideoWriter::fourcc('a', 'v', 'c', '1'), "h264 (avc1)"},
                                       std::pair{cv::VideoWriter::fourcc('m', 'p', '4', 'v'), "mpeg-4 part 2 (mp4v)"}}) {
        if (impl_->writer.open(tmp_, cv::CAP_FFMPEG, fourcc, fps, size, true)) {
            codec_ = name;
            return;
        }
    }
    error_ = "OpenCV's FFmpeg backend could not open " + path + " for H.264 or MPEG-4 video";
}

VideoWriter::~VideoWriter() {
    if (impl_->writer.isOpened()) impl_->writer.release();
    if (!tmpDir_.empty()) {
        std::error_code ec;
        std::filesystem::remove_all(tmpDir_, ec);
    }
}

void VideoWriter::write(const Image& frame) {
    if (!ok()) return;
    impl_->writer.write(toBgr(frame));
    ++frames_;
}

std::string VideoWriter::close() {
    if (!ok()) return error_;
    impl_->writer.release();
    // rename() replaces a link at the final name; it never writes through one.
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) return "cannot move the video into place at " + path_ + ": " + std::strerror(errno);
    return {};
}

}  // namespace protoplan::app
