/* SPDX-License-Identifier: MIT */
/* The libvips peer of bench/end_to_end.sh: the job in one libvips pipeline, as
 * a performance-minded user would write it. The picture is read sequentially
 * (top to bottom, in strips, on libvips' threads), scaled by SCALE (wardtone's
 * n * 179 / EXPOSURE on the stored values), converted from linear scRGB to
 * 8-bit sRGB, and written as PNG with zlib level 1 and the Sub filter.
 *
 * usage: wardtone_vips_peer IN.hdr OUT.png SCALE */
#include <stdio.h>
#include <stdlib.h>
#include <vips/vips.h>

static int fail(const char* what) {
  fprintf(stderr, "wardtone_vips_peer: %s: %s\n", what, vips_error_buffer());
  return 1;
}

int main(int argc, char** argv) {
  if (VIPS_INIT(argv[0])) return fail("vips_init");
  if (argc != 4) {
    fprintf(stderr, "usage: wardtone_vips_peer IN.hdr OUT.png SCALE\n");
    return 2;
  }
  const double scale = strtod(argv[3], NULL);
  VipsImage* in = vips_image_new_from_file(argv[1], "access", VIPS_ACCESS_SEQUENTIAL, NULL);
  if (in == NULL) return fail(argv[1]);
  VipsImage* scaled = NULL;
  VipsImage* srgb = NULL;
  int status = 0;
  if (vips_linear1(in, &scaled, scale, 0.0, NULL))
    status = fail("vips_linear1");
  else if (vips_colourspace(scaled, &srgb, VIPS_INTERPRETATION_sRGB, "source_space", VIPS_INTERPRETATION_scRGB, NULL))
    status = fail("vips_colourspace");
  else if (vips_pngsave(srgb, argv[2], "compression", 1, "filter", VIPS_FOREIGN_PNG_FILTER_SUB, NULL))
    status = fail(argv[2]);
  if (srgb != NULL) g_object_unref(srgb);
  if (scaled != NULL) g_object_unref(scaled);
  g_object_unref(in);
  vips_shutdown();
  return status;
}
