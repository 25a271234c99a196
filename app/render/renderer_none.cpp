// The renderer of a build without OSMesa: it links, and every request fails with one message.
#include "render/renderer.h"

namespace protoplan::app {

std::unique_ptr<Renderer> Renderer::create(int, int, int, std::string& error) {
    error = kNoRendererMessage;
    return nullptr;
}

bool Renderer::available() { return false; }

}  // namespace protoplan::app
