// Internal: OpenMesh writes its complaints ("PolyMeshT::add_face: complex
// edge", "Unsupported PLY format") to its own error stream; a library must
// print nothing, and guidefield reports one line of its own. While one of
// these lives, that stream is silenced. Not thread-safe (OpenMesh's streams
// are global), as OpenMesh's readers are not either.
#pragma once

#include <OpenMesh/Core/System/omstream.hh>

namespace gf {

class QuietOpenMesh {
 public:
  QuietOpenMesh() : errors_were_shown_(::omerr().is_enabled()), log_was_shown_(::omlog().is_enabled()) {
    ::omerr().disable();
    ::omlog().disable();
  }
  ~QuietOpenMesh() {
    if (errors_were_shown_) ::omerr().enable();
    if (log_was_shown_) ::omlog().enable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

 private:
  bool errors_were_shown_, log_was_shown_;
};

}  // namespace gf
