/* rbftools: text labels drawn into a float image (the legend's numbers, names
 * and title). With cairo in the build (RBFT_HAVE_CAIRO) a label is DejaVu Sans Bold
 * (Debian's fonts-dejavu-core, found through fontconfig), antialiased; without
 * it, a built-in 3x5 pixel font. Either way white over a black outline, so it
 * reads on any background. The image is premultiplied linear RGBA, row 0 at
 * the top; the text is composited in linear light. */
#ifndef RBFT_LEGEND_TEXT_H
#define RBFT_LEGEND_TEXT_H

#ifdef __cplusplus
extern "C" {
#endif

/* "cairo" or "bitmap": what rbft_draw_label draws with. */
const char *rbft_label_backend(void);

/* Height in pixels of a label's digits and capitals at `scale` (1, 2, 3: the
 * legend's sizes), and the width of `text` at that size, outline excluded
 * (the outline adds `scale` pixels on every side). */
/* One opaque pixel of rgb at (x, y) of a w x h RGBA image; outside it, nothing. */
void rbft_put_pixel(float *rgba, int w, int h, int x, int y, const float rgb[3]);

/* Composites an sw x sh cairo ARGB32 surface's bytes (8-bit premultiplied
 * sRGB, `stride` bytes a row) over rgba with its top-left at (x0, y0):
 * un-premultiplied, decoded to linear, mixed by coverage; outside the image,
 * nothing. The legend's labels and the overlays (overlay_*.h) draw this way. */
void rbft_composite_argb32(float *rgba, int width, int height, int x0, int y0,
                           const unsigned char *data, int stride, int sw, int sh);

int rbft_label_height(int scale);
int rbft_label_width(const char *text, int scale);

/* Draws text white over a black outline, its top-left corner (capitals' top)
 * at (x, y). Returns rbft_label_width. NULL image or text: draws nothing. */
int rbft_draw_label(float *rgba, int width, int height, int x, int y, int scale,
                    const char *text);

/* The 3x5 pixel font alone: digits, '.', '-', '+', ' ', ':', '/', '_', '[', ']',
 * letters A-Z a-z, each font pixel a scale x scale block of colour rgb
 * (opaque), top-left corner at (x, y). Returns the width drawn. Characters
 * outside the font are skipped. */
int rbft_draw_text(float *rgba, int width, int height, int x, int y, int scale,
                   const char *text, const float rgb[3]);

#ifdef __cplusplus
}
#endif

#endif
