/** \file size_checks.h
 * \brief Sizes a file declares, checked against the file before a parser
 * allocates them. The readers of PCL (PCD, PLY) and OpenCV (images) trust a
 * file's header: a 1 kB PCD declaring 2,000,000,000 points, or a 900 kB PNG
 * declaring 30000x30000 pixels, makes them allocate gigabytes before they
 * notice anything. These read the header themselves, in bounded memory, and
 * throw one InputError naming the file and the declared size at fault.
 */
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace topopose::io {

/** \brief The largest width or height of a camera's images (rig.yaml,
 * depth_rig.yaml): 16384 is twice 8K, and a 16384x16384 colour image is
 * already 800 MB decoded. */
constexpr int kMaxImageSide = 16384;

/** \brief A PCD file's header is well formed and the data it declares
 * (WIDTH x HEIGHT = POINTS points of the FIELDS' sizes) fits in the bytes
 * after it: ascii (at least 2 characters a value), binary (exactly the
 * declared bytes, or more) and binary_compressed (the compressed block is in
 * the file, and LZF cannot expand it to the declared size). */
void checkPcdSizes(const std::string& path);

/** \brief A PLY file's header is well formed and every element it declares
 * (element vertex N ...) fits in the bytes after it (binary: the fixed size
 * of an element; ascii: at least 2 characters a property). */
void checkPlySizes(const std::string& path);

/** \brief checkPcdSizes or checkPlySizes by the file's extension (.pcd,
 * .ply; another extension is left to the reader, which refuses it). */
void checkCloudSizes(const std::string& path);

/** \brief Width and height of an image, read from its header only (PNG,
 * JPEG, BMP, PNM/PAM/PFM, TIFF, WebP, Sun raster, Radiance HDR); nullopt for
 * another format (OpenEXR, JPEG 2000). InputError when
 * the header of a known format is malformed or truncated. */
struct ImageSize {
  /** \brief Image width and height in pixels. */
  ///@{
  int width = 0, height = 0;
  ///@}
};
/** \brief The size of the image at `path` from its header (see ImageSize). */
std::optional<ImageSize> probeImageSize(const std::string& path);

}  // namespace topopose::io
