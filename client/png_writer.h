// PNG encoding of 8-bit RGB images with zlib. stb_image_write (the obvious
// choice, and what we read PNGs back with) has its own small deflate that made
// our screenshots 1.6x larger than zlib does (584 KB against 360 KB for a
// 1280x800 frame), too big to commit as README images. GL-free: the headless
// capture hands it the pixels read back from the framebuffer.
#ifndef MOTIONGRAPH_CLIENT_PNG_WRITER_H_
#define MOTIONGRAPH_CLIENT_PNG_WRITER_H_

#include <cstdint>
#include <span>
#include <string>

#include "absl/status/statusor.h"

namespace motiongraph::client {

// PNG bytes of a width x height RGB image, rows top to bottom, 3 bytes per
// pixel, no padding. Each row gets the PNG filter with the smallest sum of
// absolute residuals (the usual heuristic). InvalidArgument when the sizes do
// not match.
absl::StatusOr<std::string> EncodePng(std::span<const std::uint8_t> rgb,
                                      int width, int height);

// Encodes and writes atomically. DataLoss naming the file when it cannot be
// written.
absl::Status WritePng(const std::string& path,
                      std::span<const std::uint8_t> rgb, int width, int height);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_PNG_WRITER_H_
