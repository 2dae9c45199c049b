// PNG output through libpng, written to a temporary file and renamed into place.
#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "safeplan/base/atomic_file.hpp"
#include "safeplan/base/error.hpp"
#include "safeplan/sim/renderer.hpp"

namespace safeplan::sim {
namespace {

// What libpng said, kept for the one error line instead of its own lines on stderr (issue
// 13, item 17: "libpng error: Write Error" before the tool's line on a full disk).
struct PngMessage {
  char text[160] = {};
  int error_number = 0;  // errno when libpng gave up (ENOSPC, EFBIG)
};

[[noreturn]] void keepError(png_structp png, png_const_charp message) {
  auto* kept = static_cast<PngMessage*>(png_get_error_ptr(png));
  kept->error_number = errno;
  std::snprintf(kept->text, sizeof kept->text, "%s", message != nullptr ? message : "");
  png_longjmp(png, 1);
}
void ignoreWarning(png_structp, png_const_charp) {}

// libpng reports errors by longjmp: nothing with a destructor lives in this frame.
bool writeRgb(std::FILE* file, const std::uint8_t* rgb, int width, int height, PngMessage& message) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, keepError, ignoreWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_init_io(png, file);
  // Fast compression: frames are written at video rates; size matters less.
  png_set_compression_level(png, 1);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    png_write_row(png, const_cast<png_bytep>(rgb + static_cast<std::size_t>(y) * static_cast<std::size_t>(width) * 3));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void writePng(const std::string& path, const Image& image, const std::string& field) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  for (std::size_t i = 0, j = 0; j < rgb.size(); i += 4, j += 3) {
    rgb[j] = image.rgba[i];
    rgb[j + 1] = image.rgba[i + 1];
    rgb[j + 2] = image.rgba[i + 2];
  }
  AtomicFile file(path, field);
  std::FILE* out = std::fopen(file.path().c_str(), "wb");
  if (!out) throw InputError(path, 0, field, std::string("cannot write the image: ") + std::strerror(errno));
  PngMessage message;
  const bool ok = writeRgb(out, rgb.data(), image.width, image.height, message);
  errno = 0;
  const bool closed = std::fclose(out) == 0;
  if (!ok || !closed) {
    const int number = !ok ? message.error_number : errno;
    std::string why = "writing the PNG image failed";
    if (!ok && message.text[0] != '\0') why += std::string(": libpng: ") + message.text;
    if (number != 0) why += std::string(" (") + std::strerror(number) + ")";
    throw InputError(path, 0, field, why);
  }
  file.commit();
}

}  // namespace safeplan::sim
