// A contact sheet of a dance (like Fig. 7 of the paper): N poses side by side, stick figures from
// forward kinematics drawn with Cairo, one panel per pose labelled with its time. PNG output.
#pragma once

#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::storage {

struct ContactSheetOptions {
  int poses = 8;           // panels, >= 1 (fewer if the motion is shorter)
  int every = 0;           // frames between poses; 0 = spread the poses over the whole motion
  int first_frame = 0;     // frame of the first pose
  int columns = 0;         // panels per row; 0 = all in one row up to 8, then rows of 8
  int panel_width = 180;   // pixels, 60..2000
  int panel_height = 260;  // pixels, 80..2000
  std::string title;       // drawn above the panels; empty: no title bar
};

struct ContactSheetSummary {
  int width = 0;  // pixels of the PNG
  int height = 0;
  int every = 0;            // frames between poses, as used
  std::vector<int> frames;  // the frame of each panel
};

// The sheet as PNG bytes. Bad options are Error(kUsage); a motion that fails Validate (NaN,
// wrong joint count) is Error(kInvalidInput) naming `motion_name`.
std::string RenderContactSheetPng(const motion::Motion& motion, const ContactSheetOptions& options,
                                  const std::string& motion_name = "motion",
                                  ContactSheetSummary* summary = nullptr);

// Renders and writes atomically to `path`.
ContactSheetSummary WriteContactSheet(const std::string& path, const motion::Motion& motion,
                                      const ContactSheetOptions& options,
                                      const std::string& motion_name = "motion");

// Frees the process-wide font caches Cairo and fontconfig keep for the labels (they would
// otherwise live until exit, which LeakSanitizer reports). Call once at the end of a program,
// when no thread draws any more; drawing again afterwards is not allowed.
void ReleaseContactSheetCaches();

}  // namespace choreo::storage
