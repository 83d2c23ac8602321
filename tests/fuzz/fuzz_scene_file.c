/* libFuzzer target for the JSON scene-file parser (tools/common/scene_file_read.c): parse
 * the input; a description that parses must write back to JSON and that JSON
 * must parse again to the same JSON (rbfrender --save-scene relies on it). */
#include "scene_file.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void fail(const char *what, const char *a, const char *b, const char *msg)
{
    fprintf(stderr, "scene file round trip: %s (%s)\n--- in:\n%s\n--- out:\n%s\n", what, msg,
            a, b ? b : "(none)");
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *json = (char *)malloc(size + 1), *out = NULL, *again = NULL;
    rbft_desc *d = (rbft_desc *)malloc(sizeof *d), *e = (rbft_desc *)malloc(sizeof *e);
    rbft_error err;
    if (!json || !d || !e)
        abort();
    memcpy(json, data, size);
    json[size] = '\0';
    rbft_desc_init(d);
    if (rbft_desc_parse(json, d, &err) == RBFT_OK) {
        if (rbft_desc_to_json(d, &out, &err) != RBFT_OK)
            fail("cannot write back", json, out, err.message);
        rbft_desc_init(e);
        if (rbft_desc_parse(out, e, &err) != RBFT_OK)
            fail("written JSON does not parse", json, out, err.message);
        if (rbft_desc_to_json(e, &again, &err) != RBFT_OK || strcmp(out, again) != 0)
            fail("second write differs", out, again, err.message);
    } else if (!err.message[0]) {
        abort();
    }
    free(out);
    free(again);
    free(json);
    free(d);
    free(e);
    return 0;
}
