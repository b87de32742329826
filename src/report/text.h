// Text on the pictures: FreeType with the DejaVu fonts of Debian's
// fonts-dejavu-core, anti-aliased and blended onto an Image.
#pragma once

#include "sherd/report/render_png.h"

#include <array>
#include <memory>
#include <string_view>

namespace sherd::text {

enum class Weight { regular, bold };

/// One FreeType library with the regular and bold faces. Not thread-safe:
/// each picture makes its own.
class Fonts {
 public:
  /// \throw IoError naming the font file when it cannot be loaded.
  Fonts();
  ~Fonts();
  Fonts(const Fonts&) = delete;
  Fonts& operator=(const Fonts&) = delete;

  /// Draws UTF-8 `text` with its baseline at y, starting at x, `size` pixels
  /// high (the em); returns the x after the last glyph.
  int draw(Image& image, int x, int y, std::string_view text, int size, std::array<std::uint8_t, 3> colour,
           Weight weight = Weight::regular);
  /// The advance width `draw` would take.
  [[nodiscard]] int width(std::string_view text, int size, Weight weight = Weight::regular);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sherd::text
