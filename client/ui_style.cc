// Fonts, scaling and theme.
#include "client/ui_style.h"

#include <filesystem>

namespace motiongraph::client {
namespace {

ImFont* g_mono = nullptr;
ImFont* g_large = nullptr;

constexpr const char* kSansPath =
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr const char* kMonoPath =
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf";

ImFont* AddFont(const char* path, float size) {
  ImGuiIO& io = ImGui::GetIO();
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    ImFontConfig config;
    config.OversampleH = 2;
    config.OversampleV = 1;
    // Latin plus arrows, geometric shapes and general punctuation for the few
    // symbols we use.
    static const ImWchar kRanges[] = {0x0020, 0x00FF, 0x2010, 0x2027, 0x2190,
                                      0x21FF, 0x2212, 0x2212, 0x2300, 0x23FF,
                                      0x25A0, 0x25FF, 0};
    if (ImFont* font =
            io.Fonts->AddFontFromFileTTF(path, size, &config, kRanges))
      return font;
  }
  ImFontConfig config;
  config.SizePixels = size;
  return io.Fonts->AddFontDefault(&config);
}

}  // namespace

void ApplyUiStyle(float scale) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  AddFont(kSansPath, 15.0f * scale);  // First font = default.
  g_mono = AddFont(kMonoPath, 13.5f * scale);
  g_large = AddFont(kSansPath, 19.0f * scale);
  io.Fonts->Build();

  ImGuiStyle style;
  ImGui::StyleColorsDark(&style);
  style.WindowRounding = 6.0f;
  style.ChildRounding = 4.0f;
  style.FrameRounding = 4.0f;
  style.PopupRounding = 4.0f;
  style.GrabRounding = 4.0f;
  style.TabRounding = 4.0f;
  style.ScrollbarRounding = 6.0f;
  style.WindowBorderSize = 0.0f;
  style.FrameBorderSize = 0.0f;
  style.WindowPadding = ImVec2(10, 10);
  style.FramePadding = ImVec2(7, 4);
  style.ItemSpacing = ImVec2(8, 6);
  style.ItemInnerSpacing = ImVec2(6, 4);
  style.IndentSpacing = 14.0f;
  style.GrabMinSize = 10.0f;
  ImVec4* c = style.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.105f, 0.115f, 0.13f, 0.97f);
  c[ImGuiCol_ChildBg] = ImVec4(0.0f, 0.0f, 0.0f, 0.0f);
  c[ImGuiCol_PopupBg] = ImVec4(0.12f, 0.13f, 0.15f, 0.98f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.08f, 0.09f, 0.10f, 1.0f);
  c[ImGuiCol_Header] = ImVec4(0.20f, 0.27f, 0.38f, 0.85f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.25f, 0.35f, 0.50f, 0.90f);
  c[ImGuiCol_HeaderActive] = ImVec4(0.28f, 0.40f, 0.58f, 1.0f);
  c[ImGuiCol_Button] = ImVec4(0.20f, 0.24f, 0.30f, 1.0f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.27f, 0.36f, 0.50f, 1.0f);
  c[ImGuiCol_ButtonActive] = ImVec4(0.30f, 0.42f, 0.60f, 1.0f);
  c[ImGuiCol_FrameBg] = ImVec4(0.17f, 0.19f, 0.23f, 1.0f);
  c[ImGuiCol_FrameBgHovered] = ImVec4(0.21f, 0.25f, 0.31f, 1.0f);
  c[ImGuiCol_FrameBgActive] = ImVec4(0.24f, 0.30f, 0.38f, 1.0f);
  c[ImGuiCol_SliderGrab] = ImVec4(0.40f, 0.58f, 0.95f, 1.0f);
  c[ImGuiCol_SliderGrabActive] = ImVec4(0.50f, 0.66f, 1.0f, 1.0f);
  c[ImGuiCol_CheckMark] = ImVec4(0.50f, 0.68f, 1.0f, 1.0f);
  c[ImGuiCol_PlotHistogram] = ImVec4(0.33f, 0.55f, 1.0f, 1.0f);
  c[ImGuiCol_PlotLines] = ImVec4(0.55f, 0.70f, 1.0f, 1.0f);
  c[ImGuiCol_Separator] = ImVec4(0.25f, 0.27f, 0.31f, 1.0f);
  c[ImGuiCol_TitleBg] = c[ImGuiCol_MenuBarBg];
  c[ImGuiCol_TitleBgActive] = ImVec4(0.13f, 0.16f, 0.21f, 1.0f);
  c[ImGuiCol_TableHeaderBg] = ImVec4(0.15f, 0.17f, 0.21f, 1.0f);
  c[ImGuiCol_TableRowBgAlt] = ImVec4(1.0f, 1.0f, 1.0f, 0.03f);
  style.ScaleAllSizes(scale);
  ImGui::GetStyle() = style;
}

ImFont* MonoFont() { return g_mono != nullptr ? g_mono : ImGui::GetFont(); }
ImFont* LargeFont() { return g_large != nullptr ? g_large : ImGui::GetFont(); }

}  // namespace motiongraph::client
