#include "gl_frame.h"

#define GLFW_INCLUDE_GLEXT
#include <GLFW/glfw3.h>

#include <stdexcept>

namespace penumbra {

namespace {

// OpenGL 3.0's framebuffer objects: not in libGL's OpenGL 1.1 exports, so loaded at run time.
struct FramebufferFunctions {
  PFNGLGENFRAMEBUFFERSPROC gen = nullptr;
  PFNGLDELETEFRAMEBUFFERSPROC del = nullptr;
  PFNGLBINDFRAMEBUFFERPROC bind = nullptr;
  PFNGLFRAMEBUFFERTEXTURE2DPROC texture2D = nullptr;
  PFNGLBLITFRAMEBUFFERPROC blit = nullptr;
};
FramebufferFunctions gl;

template <typename F>
void Load(F& f, const char* name) {
  f = reinterpret_cast<F>(glfwGetProcAddress(name));
  if (!f) throw std::runtime_error(std::string("OpenGL 3.3: ") + name + " is missing");
}

}  // namespace

GlFrame::GlFrame() {
  Load(gl.gen, "glGenFramebuffers");
  Load(gl.del, "glDeleteFramebuffers");
  Load(gl.bind, "glBindFramebuffer");
  Load(gl.texture2D, "glFramebufferTexture2D");
  Load(gl.blit, "glBlitFramebuffer");
  glGenTextures(1, &texture_);
  gl.gen(1, &framebuffer_);
}

GlFrame::~GlFrame() {
  gl.del(1, &framebuffer_);
  glDeleteTextures(1, &texture_);
}

void GlFrame::Upload(const DisplayImage& image) {
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (image.width != width_ || image.height != height_) {
    width_ = image.width;
    height_ = image.height;
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_, height_, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.bind(GL_READ_FRAMEBUFFER, framebuffer_);
    gl.texture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    gl.bind(GL_READ_FRAMEBUFFER, 0);
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  }
  glBindTexture(GL_TEXTURE_2D, 0);
}

void GlFrame::Draw(int width, int height) const {
  gl.bind(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  glClearColor(0.1f, 0.1f, 0.1f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  if (width_ == 0) return;
  gl.bind(GL_READ_FRAMEBUFFER, framebuffer_);
  gl.bind(GL_DRAW_FRAMEBUFFER, 0);
  // The texture's row 0 is the image's top row: blit it to the window's top (y = height).
  const bool same = width == width_ && height == height_;
  gl.blit(0, 0, width_, height_, 0, height, width, 0, GL_COLOR_BUFFER_BIT, same ? GL_NEAREST : GL_LINEAR);
  gl.bind(GL_READ_FRAMEBUFFER, 0);
}

DisplayImage GlFrame::ReadWindow(int width, int height) {
  DisplayImage image;
  image.width = width;
  image.height = height;
  std::vector<uint8_t> bottomUp(size_t(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
  image.rgba.resize(bottomUp.size());
  const size_t row = size_t(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(&bottomUp[size_t(height - 1 - y) * row], row, &image.rgba[size_t(y) * row]);
  return image;
}

}  // namespace penumbra
