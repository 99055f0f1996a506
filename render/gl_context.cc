#include "render/gl_context.h"

#include "common/error.h"

namespace brhpo::render {
namespace {

constexpr int kDummySize = 4;  // pixels per side of the buffer OSMesa binds; FBOs do the work

}  // namespace

GlContext::GlContext() : dummy_(4 * kDummySize * kDummySize, 0) {
  // A core profile of at least 3.3 (llvmpipe answers with 4.5).
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (context_ == nullptr) {
    throw Error(
        "render: OSMesa could not create an OpenGL 3.3 core-profile context (is Mesa's "
        "libosmesa6 with the llvmpipe driver installed? GALLIUM_DRIVER must not name a "
        "missing driver)");
  }
  MakeCurrent();

  // Resolve every entry point beyond GL 1.1.
#define BRHPO_GL_RESOLVE(type, name)                                          \
  api_.name = reinterpret_cast<type>(OSMesaGetProcAddress("gl" #name));       \
  if (api_.name == nullptr) {                                                 \
    OSMesaDestroyContext(context_);                                           \
    throw Error("render: OSMesa context lacks the OpenGL function gl" #name); \
  }
  BRHPO_GL_FUNCTIONS(BRHPO_GL_RESOLVE)
#undef BRHPO_GL_RESOLVE

  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  renderer_ = renderer != nullptr ? renderer : "";
  version_ = version != nullptr ? version : "";
}

GlContext::~GlContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

void GlContext::MakeCurrent() {
  if (OSMesaGetCurrentContext() == context_) return;
  if (!OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, kDummySize, kDummySize)) {
    throw Error("render: OSMesaMakeCurrent failed");
  }
}

}  // namespace brhpo::render
