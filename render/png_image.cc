#include "render/png_image.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <png.h>

namespace spmtwin::render {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

[[noreturn]] void PngError(png_structp, png_const_charp message) {
  throw std::runtime_error(message);
}

}  // namespace

void WritePng(const RgbImage& image, const std::string& path, int compression, bool all_filters) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error(path + ": cannot open the file for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, PngError, nullptr);
  png_infop info = png_create_info_struct(png);
  try {
    png_init_io(png, file.get());
    png_set_compression_level(png, compression);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, all_filters ? PNG_ALL_FILTERS : PNG_FILTER_UP);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                 static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) {
      png_write_row(png, const_cast<png_bytep>(image.At(0, y)));
    }
    png_write_end(png, nullptr);
  } catch (const std::runtime_error& error) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": cannot write PNG: " + error.what());
  }
  png_destroy_write_struct(&png, &info);
  // The last bytes reach the file only now: a full disk shows here.
  std::FILE* raw = file.release();
  const bool flushed = std::fflush(raw) == 0 && !std::ferror(raw);
  const int saved = errno;
  if (std::fclose(raw) != 0 || !flushed) {
    throw std::runtime_error(path +
                             ": cannot write PNG: " + std::strerror(flushed ? errno : saved));
  }
}

RgbImage ReadPng(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw std::runtime_error(path + ": cannot open the file for reading");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, PngError, nullptr);
  png_infop info = png_create_info_struct(png);
  RgbImage image;
  try {
    png_init_io(png, file.get());
    png_read_info(png, info);
    image.width = static_cast<int>(png_get_image_width(png, info));
    image.height = static_cast<int>(png_get_image_height(png, info));
    const int channels = png_get_channels(png, info);
    if (png_get_bit_depth(png, info) != 8 || (channels != 3 && channels != 4)) {
      throw std::runtime_error("only 8-bit RGB or RGBA images are read");
    }
    std::vector<std::uint8_t> row(static_cast<std::size_t>(image.width) * channels);
    image.pixels.resize(static_cast<std::size_t>(image.width) * image.height * 3);
    for (int y = 0; y < image.height; ++y) {
      png_read_row(png, row.data(), nullptr);
      for (int x = 0; x < image.width; ++x) {
        for (int c = 0; c < 3; ++c) {
          image.pixels[3 * (static_cast<std::size_t>(y) * image.width + x) + c] =
              row[static_cast<std::size_t>(x) * channels + c];
        }
      }
    }
  } catch (const std::runtime_error& error) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path + ": cannot read PNG: " + error.what());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace spmtwin::render
