#pragma once
// The rendered frame on the window (OpenGL 3.3 core): an RGBA8 texture, updated in place
// when the size is unchanged, drawn by blitting it from a framebuffer object onto the
// window's (scaled, flipped: the texture's row 0 is the image's top), and the window read
// back into an image for --screenshot and --ui-screenshot. Needs a current context.

#include <cstdint>
#include <vector>

#include "penumbra/view/display_image.h"

namespace penumbra {

class GlFrame {
 public:
  GlFrame();  // loads the framebuffer-object functions through GLFW; throws if missing
  ~GlFrame();
  GlFrame(const GlFrame&) = delete;
  GlFrame& operator=(const GlFrame&) = delete;

  void Upload(const DisplayImage& image);
  // Clears the window's framebuffer (width x height pixels) and draws the frame over all of it.
  void Draw(int width, int height) const;
  // The window's framebuffer as RGBA8, row 0 at the top.
  static DisplayImage ReadWindow(int width, int height);

 private:
  unsigned texture_ = 0, framebuffer_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace penumbra
