#include "text.h"

#include "sherd/errors.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <string>

#ifndef SHERD_FONT_DIR
#define SHERD_FONT_DIR "/usr/share/fonts/truetype/dejavu"
#endif

namespace sherd::text {
namespace {

/// Next code point of UTF-8 `text` from `i` (invalid bytes read as '?').
char32_t next_code_point(std::string_view text, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i++);
  int more = lead < 0x80 ? 0 : (lead >> 5) == 6 ? 1 : (lead >> 4) == 14 ? 2 : (lead >> 3) == 30 ? 3 : -1;
  if (more < 0) return U'?';
  char32_t c = more == 0 ? lead : lead & (0x3f >> more);
  for (; more > 0; --more) {
    if (i >= text.size() || (byte(i) & 0xc0) != 0x80) return U'?';
    c = (c << 6) | (byte(i++) & 0x3f);
  }
  return c;
}

}  // namespace

struct Fonts::Impl {
  FT_Library library = nullptr;
  FT_Face faces[2] = {nullptr, nullptr};
};

Fonts::Fonts() : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library) != 0) throw IoError("freetype", "cannot initialise FreeType");
  const char* files[2] = {SHERD_FONT_DIR "/DejaVuSans.ttf", SHERD_FONT_DIR "/DejaVuSans-Bold.ttf"};
  for (int k = 0; k < 2; ++k)
    if (FT_New_Face(impl_->library, files[k], 0, &impl_->faces[k]) != 0) {
      FT_Done_FreeType(impl_->library);
      throw IoError(files[k], "cannot load the font for the picture's text (Debian package fonts-dejavu-core)");
    }
}

Fonts::~Fonts() {
  for (FT_Face face : impl_->faces)
    if (face) FT_Done_Face(face);
  FT_Done_FreeType(impl_->library);
}

namespace {

/// Lays out UTF-8 `text` from pen position `pen` (26.6 fixed point) with
/// kerning: calls visit(slot, pen) for each glyph loaded with `flags`;
/// returns the pen after the last.
template <class Visit>
long lay_out(FT_Face face, std::string_view text, long pen, FT_Int32 flags, Visit&& visit) {
  FT_UInt previous = 0;
  for (std::size_t i = 0; i < text.size();) {
    const FT_UInt glyph = FT_Get_Char_Index(face, next_code_point(text, i));
    if (previous && glyph && FT_HAS_KERNING(face)) {
      FT_Vector kerning;
      FT_Get_Kerning(face, previous, glyph, FT_KERNING_DEFAULT, &kerning);
      pen += kerning.x;
    }
    previous = glyph;
    if (FT_Load_Glyph(face, glyph, flags) != 0) continue;
    visit(face->glyph, pen);
    pen += face->glyph->advance.x;
  }
  return pen;
}

}  // namespace

int Fonts::draw(Image& image, int x, int y, std::string_view text, int size, std::array<std::uint8_t, 3> colour,
                Weight weight) {
  FT_Face face = impl_->faces[weight == Weight::bold ? 1 : 0];
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(std::max(1, size)));
  const long end = lay_out(face, text, static_cast<long>(x) << 6, FT_LOAD_RENDER, [&](FT_GlyphSlot slot, long pen) {
    const FT_Bitmap& bitmap = slot->bitmap;
    const int left = static_cast<int>((pen + 32) >> 6) + slot->bitmap_left, top = y - slot->bitmap_top;
    for (unsigned row = 0; row < bitmap.rows; ++row) {
      const int py = top + static_cast<int>(row);
      if (py < 0 || py >= image.height) continue;
      for (unsigned col = 0; col < bitmap.width; ++col) {
        const int px = left + static_cast<int>(col);
        if (px < 0 || px >= image.width) continue;
        const int alpha = bitmap.buffer[row * static_cast<unsigned>(bitmap.pitch) + col];
        if (alpha == 0) continue;
        std::uint8_t* out = image.rgb.data() + (static_cast<std::size_t>(py) * image.width + px) * 3;
        for (int k = 0; k < 3; ++k)
          out[k] = static_cast<std::uint8_t>((colour[k] * alpha + out[k] * (255 - alpha) + 127) / 255);
      }
    }
  });
  return static_cast<int>((end + 32) >> 6);
}

int Fonts::width(std::string_view text, int size, Weight weight) {
  FT_Face face = impl_->faces[weight == Weight::bold ? 1 : 0];
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(std::max(1, size)));
  return static_cast<int>((lay_out(face, text, 0, FT_LOAD_DEFAULT, [](FT_GlyphSlot, long) {}) + 32) >> 6);
}

}  // namespace sherd::text
