/* rbfview: a tiny built-in 5 x 7 bitmap font for the overlay (no font files,
 * no SDL_ttf). Lower case is drawn as upper case; characters without a glyph
 * are drawn as '?'. */
#ifndef RBFVIEW_FONT_H
#define RBFVIEW_FONT_H

#include <stdint.h>

#define RBFV_GLYPH_W 5
#define RBFV_GLYPH_H 7
#define RBFV_CELL_W 6 /* glyph + 1 column of spacing */
#define RBFV_CELL_H 9 /* glyph + 2 rows of spacing */

/* Size in pixels of text drawn at the given integer scale (lines split at '\n'). */
void rbfv_text_size(const char *text, int scale, int *width, int *height);

/* Draws text into a w x h buffer of 0xAARRGGBB pixels at (x, y), clipped. */
void rbfv_draw_text(uint32_t *pixels, int w, int h, int x, int y, int scale,
                    const char *text, uint32_t color);

#endif
