/* The CIF tokenizer (cif_lexer.h). A quoted string ends at its quote followed by
 * a blank or the line's end, so 'it's' is one value; a text field starts with a
 * ';' at a line's start and ends at the next line that starts with one. */
#include "cif_lexer.h"

#include <ctype.h>
#include <string.h>

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

int cif_starts_nocase(const char *s, const char *prefix)
{
    for (; *prefix; s++, prefix++)
        if (tolower((unsigned char)*s) != tolower((unsigned char)*prefix))
            return 0;
    return 1;
}

/* A text field: from a line starting with ';' to the next such line; its
 * content is never needed (no _atom_site value is a text field in practice). */
static int skip_text_field(cif_lexer *x, cif_token *t)
{
    const unsigned long long start = x->lr.lineno;
    int r;
    while ((r = io_lines_next(&x->lr, x->err, &x->st)) > 0)
        if (x->lr.line[0] == ';') {
            x->pos = 1;
            t->kind = CIF_VALUE;
            t->s = "";
            t->text = 1;
            t->line = start;
            return CIF_VALUE;
        }
    if (r == 0)
        x->st = io_fail(x->err, RBF_IO_ERR_TRUNCATED, start,
                        "the text field opened by ';' here is not closed by a line "
                        "starting with ';'");
    return t->kind = CIF_ERROR;
}

int cif_next_token(cif_lexer *x, cif_token *t)
{
    char *l;
    size_t end;
    memset(t, 0, sizeof *t);
    for (;;) {
        if (!x->have_line) {
            int r = io_lines_next(&x->lr, x->err, &x->st);
            if (r <= 0)
                return t->kind = r == 0 ? CIF_END : CIF_ERROR;
            x->have_line = 1;
            x->pos = 0;
            if (x->lr.line[0] == ';')
                return skip_text_field(x, t);
        }
        l = x->lr.line;
        while (is_blank(l[x->pos]))
            x->pos++;
        if (l[x->pos] && l[x->pos] != '#')
            break;
        x->have_line = 0;
    }
    t->line = x->lr.lineno;
    if (l[x->pos] == '\'' || l[x->pos] == '"') {
        const char q = l[x->pos];
        const size_t from = x->pos + 1;
        for (end = from; l[end] && !(l[end] == q && (l[end + 1] == '\0' || is_blank(l[end + 1])));
             end++)
            ;
        if (!l[end]) {
            x->st = io_fail(x->err, RBF_IO_ERR_PARSE, t->line,
                            "the string opened by %c at character %zu is not closed on its "
                            "line", q, x->pos + 1);
            return t->kind = CIF_ERROR;
        }
        l[end] = '\0';
        x->pos = end + 1;
        t->s = l + from;
        return t->kind = CIF_VALUE;
    }
    t->s = l + x->pos;
    for (end = x->pos; l[end] && !is_blank(l[end]); end++)
        ;
    x->pos = l[end] ? end + 1 : end;
    l[end] = '\0';
    if (t->s[0] == '_')
        return t->kind = CIF_TAG;
    if (io_streq_nocase(t->s, "loop_"))
        return t->kind = CIF_LOOP;
    if (cif_starts_nocase(t->s, "data_"))
        return t->kind = CIF_DATA;
    if (cif_starts_nocase(t->s, "save_") || io_streq_nocase(t->s, "global_") ||
        io_streq_nocase(t->s, "stop_"))
        return t->kind = CIF_OTHER;
    t->missing = (t->s[0] == '?' || t->s[0] == '.') && t->s[1] == '\0';
    return t->kind = CIF_VALUE;
}
