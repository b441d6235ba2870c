// The web client's one page (client/web/index.html, embedded at build time so
// that the server is a single file to run). The server replaces the
// placeholder "/*INITIAL_STATE*/null" with the latest frame and the probe
// history, so the page shows the run before its first live event.
#pragma once

namespace cosim::client {

extern const char* const kWebPage;
inline constexpr const char* kInitialStatePlaceholder = "/*INITIAL_STATE*/null";

}  // namespace cosim::client
