// Dear ImGui look and high-DPI handling: fonts rasterised at the monitor's
// content scale (so text is sharp on high-DPI screens rather than stretched),
// sizes scaled to match, and a calm dark theme with the accent colours the
// scene uses. Requires an ImGui context.
#ifndef MOTIONGRAPH_CLIENT_UI_STYLE_H_
#define MOTIONGRAPH_CLIENT_UI_STYLE_H_

#include "imgui.h"

namespace motiongraph::client {

// Rebuilds fonts and style for `scale` (1 = 96 dpi). DejaVu Sans is used when
// installed (fonts-dejavu-core), else ImGui's built-in font. The caller
// re-uploads the font texture (ImGui_ImplOpenGL3_CreateFontsTexture) when this
// runs after the first frame.
void ApplyUiStyle(float scale);

// The monospace font for logs and numbers (the default font when none was
// loaded).
ImFont* MonoFont();
// A larger font for banners.
ImFont* LargeFont();

// Colours shared by panels and overlays.
inline const ImVec4 kColorOk{0.35f, 0.80f, 0.45f, 1.0f};
inline const ImVec4 kColorWarn{0.95f, 0.72f, 0.25f, 1.0f};
inline const ImVec4 kColorError{0.95f, 0.35f, 0.30f, 1.0f};
inline const ImVec4 kColorMuted{0.62f, 0.65f, 0.70f, 1.0f};
inline const ImVec4 kColorPath{0.33f, 0.55f, 1.0f, 1.0f};

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_UI_STYLE_H_
