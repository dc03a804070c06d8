// Animated GIF output through giflib: one global palette by median cut (GifQuantizeBuffer) over
// frames sampled from the animation, each frame mapped to it, streamed into an atomic file.
#include <gif_lib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "tstn/evaluation/report/render.h"
#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"

namespace tstn::eval {
namespace {

int write_bytes(GifFileType* gif, const GifByteType* data, int length) {
  auto* out = static_cast<std::ostream*>(gif->UserData);
  out->write(reinterpret_cast<const char*>(data), length);
  return *out ? length : 0;
}

void check(bool ok, const std::filesystem::path& path, const char* what) {
  if (!ok) throw IoError(std::string("giflib failed to ") + what, {path.string()});
}

void check_frame(const Image& image, int width, int height, int t, const std::filesystem::path& path) {
  if (image.width != width || image.height != height ||
      image.rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    throw InvalidInput("write_gif: frame " + std::to_string(t) + " is " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + ", frame 0 " + std::to_string(width) + "x" + std::to_string(height),
                       {path.string()});
  }
}

// The palette's nearest colour to each 6-bit-a-channel colour, found when first asked.
class PaletteMap {
 public:
  explicit PaletteMap(const std::vector<GifColorType>& palette) : palette_(palette), index_(1 << 18, -1) {}

  GifByteType operator()(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const int key = ((r >> 2) << 12) | ((g >> 2) << 6) | (b >> 2);
    int& found = index_[static_cast<std::size_t>(key)];
    if (found < 0) {
      // The centre of the 4-level cell (its top for the brightest, so that white stays white),
      // against every palette colour.
      const auto centre = [](std::uint8_t v) { return v >= 252 ? 255 : (v & ~3) + 2; };
      const int cr = centre(r), cg = centre(g), cb = centre(b);
      long best = -1;
      for (std::size_t k = 0; k < palette_.size(); ++k) {
        const long dr = palette_[k].Red - cr, dg = palette_[k].Green - cg, db = palette_[k].Blue - cb;
        const long d = dr * dr + dg * dg + db * db;
        if (best < 0 || d < best) {
          best = d;
          found = static_cast<int>(k);
        }
      }
    }
    return static_cast<GifByteType>(found);
  }

 private:
  const std::vector<GifColorType>& palette_;
  std::vector<int> index_;
};

}  // namespace

void write_gif(const std::filesystem::path& path, int count, const std::function<Image(int)>& frame, double fps) {
  if (count <= 0) throw InvalidInput("write_gif: no frames to write", {path.string()});
  if (!(fps > 0) || !std::isfinite(fps)) throw InvalidInput("write_gif: the frame rate must be positive", {path.string()});
  // The palette from up to 8 frames spread over the animation, stacked into one buffer.
  const int samples = std::min(count, 8);
  std::vector<GifByteType> red, green, blue;
  int width = 0, height = 0;
  for (int s = 0; s < samples; ++s) {
    const int t = samples == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(s) * (count - 1) / (samples - 1)));
    const Image image = frame(t);
    if (s == 0) {
      width = image.width;
      height = image.height;
    }
    check_frame(image, width, height, t, path);
    for (std::size_t p = 0; p < image.rgb.size(); p += 3) {
      red.push_back(image.rgb[p]);
      green.push_back(image.rgb[p + 1]);
      blue.push_back(image.rgb[p + 2]);
    }
  }
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) {
    throw InvalidInput("write_gif: a frame must be 1 to 65535 pixels a side", {path.string()});
  }
  int colours = 256;
  std::vector<GifColorType> palette(256);
  std::vector<GifByteType> quantised(red.size());
  check(GifQuantizeBuffer(static_cast<unsigned>(width), static_cast<unsigned>(height * samples), &colours, red.data(),
                          green.data(), blue.data(), quantised.data(), palette.data()) == GIF_OK,
        path, "choose the palette");
  // giflib's median cut works on 5 bits a channel, so white comes back as 248: each colour becomes
  // the mean of the sample pixels it stands for.
  std::array<std::array<double, 4>, 256> sums{};
  for (std::size_t p = 0; p < quantised.size(); ++p) {
    auto& sum = sums[quantised[p]];
    sum[0] += red[p];
    sum[1] += green[p];
    sum[2] += blue[p];
    sum[3] += 1.0;
  }
  for (std::size_t k = 0; k < 256; ++k) {
    if (sums[k][3] == 0) continue;
    palette[k].Red = static_cast<GifByteType>(std::lround(sums[k][0] / sums[k][3]));
    palette[k].Green = static_cast<GifByteType>(std::lround(sums[k][1] / sums[k][3]));
    palette[k].Blue = static_cast<GifByteType>(std::lround(sums[k][2] / sums[k][3]));
  }
  palette.resize(256);  // a global colour table of 2^8 entries; the unused ones stay black
  red = green = blue = quantised = {};
  PaletteMap nearest(palette);
  // Hundredths of a second a frame; viewers draw delays under 2 as 10.
  const int delay = std::max(2, static_cast<int>(std::lround(100.0 / fps)));

  geometry::write_file_atomically(path, [&](std::ostream& out) {
    int error = 0;
    GifFileType* gif = EGifOpen(&out, write_bytes, &error);
    check(gif != nullptr, path, "start the file");
    const auto close = [&gif] {
      int ignored = 0;
      if (gif) EGifCloseFile(gif, &ignored);
      gif = nullptr;
    };
    try {
      EGifSetGifVersion(gif, true);  // GIF89a: delays and looping
      std::unique_ptr<ColorMapObject, void (*)(ColorMapObject*)> map(GifMakeMapObject(256, palette.data()), GifFreeMapObject);
      check(map != nullptr, path, "make the palette");
      check(EGifPutScreenDesc(gif, width, height, 8, 0, map.get()) == GIF_OK, path, "write the screen");
      // Loop for ever (the NETSCAPE2.0 application extension, a count of 0).
      static const GifByteType kNetscape[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
      static const GifByteType kLoop[] = {1, 0, 0};
      check(EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
                EGifPutExtensionBlock(gif, sizeof kNetscape, kNetscape) == GIF_OK &&
                EGifPutExtensionBlock(gif, sizeof kLoop, kLoop) == GIF_OK && EGifPutExtensionTrailer(gif) == GIF_OK,
            path, "write the loop");
      std::vector<GifByteType> line(static_cast<std::size_t>(width));
      for (int t = 0; t < count; ++t) {
        const Image image = frame(t);
        check_frame(image, width, height, t, path);
        GraphicsControlBlock control{DISPOSAL_UNSPECIFIED, false, delay, NO_TRANSPARENT_COLOR};
        GifByteType extension[4];
        const std::size_t length = EGifGCBToExtension(&control, extension);
        check(EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(length), extension) == GIF_OK, path,
              "write a frame's delay");
        check(EGifPutImageDesc(gif, 0, 0, width, height, false, nullptr) == GIF_OK, path, "start a frame");
        for (int y = 0; y < height; ++y) {
          const std::uint8_t* row = image.rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width) * 3;
          for (int x = 0; x < width; ++x) line[static_cast<std::size_t>(x)] = nearest(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
          check(EGifPutLine(gif, line.data(), width) == GIF_OK, path, "write a frame");
        }
      }
      check(EGifCloseFile(gif, &error) == GIF_OK, path, "finish the file");
      gif = nullptr;
    } catch (...) {
      close();
      throw;
    }
  });
}

}  // namespace tstn::eval
