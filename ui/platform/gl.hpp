// The OpenGL function table the ImGui OpenGL3 backend draws through, filled from a
// get-proc-address function: glfwGetProcAddress in a window, OSMesaGetProcAddress off-screen.
// Nothing links libGL or libOSMesa by name, so both paths live in one binary (their symbols
// clash when both are linked).
#pragma once

namespace shoal::gl {

using Proc = void (*)();
using GetProcAddress = Proc (*)(const char* name);

// Loads every function of the backend's table for the current context; false when the context
// is older than OpenGL 3 or a function is missing.
bool load(GetProcAddress get);

// Frame helpers for the platform layer (the table is otherwise private to the backend).
void begin_frame(int width, int height, float r, float g, float b);
// Reads the current framebuffer as RGBA rows, top row first.
void read_rgba(int width, int height, unsigned char* out);

}  // namespace shoal::gl
