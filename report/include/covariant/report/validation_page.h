#pragma once

// The HTML report of `covariant validate --report`: one self-contained page (images as PNG data
// URIs, CSS inline, no script, no external reference) that says what was compared, what agreed,
// what differed and why.

#include <covariant/renderer/culling.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>
#include <covariant/scenes/scene.h>

#include <string>

namespace covariant {

// What the page shows beside the comparison itself.
struct ValidationPage {
  const ValidationReport* report = nullptr;
  const Scene* scene = nullptr;               // the instances' table and names
  const ShadingRegistry* registry = nullptr;  // what each variant computes
  const CullReport* culling = nullptr;        // back faces of the same view
  std::string date;                           // when the report was made, as printed
  std::string commandLine;                    // that made it; empty: called as a library
};

std::string validationPageHtml(const ValidationPage& page);

// "2026-12-18 11:30:00 UTC": the time now, as a page's `date` says it.
std::string utcNow();

}  // namespace covariant
