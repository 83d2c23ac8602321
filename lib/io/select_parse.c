/* Selections (docs/selections.md), the parser: the text is split into words
 * and parentheses and parsed by recursive descent (and/or < not < primary)
 * into a small array of nodes (lib/io/select_internal.h). Every error names
 * the character position and the token, so a user can fix the text. */
#include "select_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct sel_keyword {
    const char *word;
    int op, kind, numbers; /* numbers: how many a region takes */
} sel_keyword;

static const sel_keyword keywords[] = {
    {"all", S_ALL, K_NONE, 0},        {"name", S_NAME, K_STR, 0},
    {"resname", S_RESNAME, K_STR, 0}, {"element", S_ELEMENT, K_STR, 0},
    {"chain", S_CHAIN, K_STR, 0},     {"chainID", S_CHAIN, K_STR, 0},
    {"segid", S_SEGID, K_STR, 0},     {"resid", S_RESID, K_INT, 0},
    {"index", S_INDEX, K_INT, 0},     {"type", S_TYPE, K_INT, 0},
    {"protein", S_PROTEIN, K_NONE, 0}, {"water", S_WATER, K_NONE, 0},
    {"ions", S_IONS, K_NONE, 0},      {"sphere", S_SPHERE, K_GEO, 4},
    {"box", S_BOX, K_GEO, 6}};

const char *io_selection_keyword(int op)
{
    size_t k;
    for (k = 0; k < sizeof keywords / sizeof keywords[0]; k++)
        if (keywords[k].op == op)
            return keywords[k].word;
    return "?";
}

typedef struct sel_parser {
    const char *s;
    size_t pos;           /* start of the current token */
    size_t len;           /* its length; 0 at the end */
    rbf_selection *sel;
    rbf_io_error *err;
    int depth;
} sel_parser;

/* ------------------------------------------------------------------ tokens */
static void next_token(sel_parser *p)
{
    size_t i = p->pos + p->len;
    while (p->s[i] == ' ' || p->s[i] == '\t' || p->s[i] == '\n' || p->s[i] == '\r')
        i++;
    p->pos = i;
    if (p->s[i] == '(' || p->s[i] == ')') {
        p->len = 1;
        return;
    }
    while (p->s[i] && !strchr(" \t\n\r()", p->s[i]))
        i++;
    p->len = i - p->pos;
}

static int is(const sel_parser *p, const char *word)
{
    return p->len == strlen(word) && strncmp(p->s + p->pos, word, p->len) == 0;
}

static const sel_keyword *keyword_of(const sel_parser *p)
{
    size_t k;
    for (k = 0; k < sizeof keywords / sizeof keywords[0]; k++)
        if (is(p, keywords[k].word))
            return &keywords[k];
    return NULL;
}

/* A word that ends a keyword's list of values. */
static int ends_values(const sel_parser *p)
{
    return p->len == 0 || is(p, "(") || is(p, ")") || is(p, "and") || is(p, "or") ||
           is(p, "not") || keyword_of(p) != NULL;
}

static rbf_status fail_at(sel_parser *p, const char *what)
{
    char token[40];
    if (p->len == 0)
        snprintf(token, sizeof token, "end of text");
    else
        snprintf(token, sizeof token, "'%.*s'", (int)(p->len < 32 ? p->len : 32),
                 p->s + p->pos);
    return io_fail(p->err, RBF_IO_ERR_SELECTION, 0,
                   "selection '%.60s%s': at character %zu, %s: %s", p->s,
                   strlen(p->s) > 60 ? "..." : "", p->pos + 1, token, what);
}

/* ------------------------------------------------------------------- nodes */
static int grow(void **a, size_t n, size_t elem)
{
    /* the capacity is 8, then doubles each time n reaches it */
    void *q;
    if (n != 0 && (n < 8 || (n & (n - 1)) != 0))
        return 0;
    q = realloc(*a, (n < 8 ? 8 : 2 * n) * elem);
    if (!q)
        return -1;
    *a = q;
    return 0;
}

static int new_node(sel_parser *p, int op)
{
    rbf_selection *s = p->sel;
    sel_node *n;
    if (s->n_nodes == SEL_MAX_NODES) {
        fail_at(p, "more than 10000 terms and operators");
        return -1;
    }
    if (grow((void **)&s->nodes, s->n_nodes, sizeof *s->nodes)) {
        io_fail(p->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for a selection");
        return -1;
    }
    n = &s->nodes[s->n_nodes];
    memset(n, 0, sizeof *n);
    n->op = op;
    n->a = n->b = -1;
    n->first = op >= S_RESID && op <= S_TYPE ? s->n_ranges : s->n_patterns;
    return (int)s->n_nodes++;
}

static rbf_status add_pattern(sel_parser *p, size_t node)
{
    rbf_selection *s = p->sel;
    char *c;
    if (grow((void **)&s->patterns, s->n_patterns, sizeof *s->patterns) ||
        !(c = (char *)malloc(p->len + 1)))
        return io_fail(p->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for a selection");
    memcpy(c, p->s + p->pos, p->len);
    c[p->len] = '\0';
    s->patterns[s->n_patterns++] = c;
    s->nodes[node].count++;
    return RBF_OK;
}

/* An integer of at most 18 digits, optionally signed, at s; returns its end or NULL. */
static const char *parse_int(const char *s, const char *end, long long *v)
{
    const char *d = s + (s < end && (*s == '-' || *s == '+'));
    long long x = 0;
    int digits = 0;
    while (d < end && isdigit((unsigned char)*d) && digits < 18)
        x = 10 * x + (*d++ - '0'), digits++;
    if (digits == 0 || (d < end && isdigit((unsigned char)*d)))
        return NULL;
    *v = *s == '-' ? -x : x;
    return d;
}

/* "N", "A:B" or "A-B" (inclusive); "A to B" spans three words. */
static rbf_status add_range(sel_parser *p, size_t node)
{
    rbf_selection *s = p->sel;
    const char *w = p->s + p->pos, *end = w + p->len, *q;
    sel_range r;
    if (!(q = parse_int(w, end, &r.lo)))
        return fail_at(p, "not an integer or a range such as 1:10 or 1-10");
    r.hi = r.lo;
    if (q < end && (*q == ':' || *q == '-')) {
        const char *e = parse_int(q + 1, end, &r.hi);
        if (!e || e != end)
            return fail_at(p, "not an integer or a range such as 1:10 or 1-10");
    } else if (q != end) {
        return fail_at(p, "not an integer or a range such as 1:10 or 1-10");
    } else {
        size_t save_pos = p->pos, save_len = p->len;
        next_token(p);
        if (is(p, "to")) {
            next_token(p);
            if (!(q = parse_int(p->s + p->pos, p->s + p->pos + p->len, &r.hi)) ||
                q != p->s + p->pos + p->len)
                return fail_at(p, "'to' needs an integer after it");
        } else {
            p->pos = save_pos;
            p->len = save_len;
        }
    }
    if (r.hi < r.lo)
        return fail_at(p, "range ends below its start");
    if (grow((void **)&s->ranges, s->n_ranges, sizeof *s->ranges))
        return io_fail(p->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for a selection");
    s->ranges[s->n_ranges++] = r;
    s->nodes[node].count++;
    return RBF_OK;
}

static rbf_status add_numbers(sel_parser *p, const sel_keyword *k, size_t node)
{
    static const char *const box_names[6] = {"x0", "x1", "y0", "y1", "z0", "z1"};
    double *g = p->sel->nodes[node].geo;
    int i;
    for (i = 0; i < k->numbers; i++) {
        char buf[64], *e;
        next_token(p);
        if (p->len == 0 || p->len >= sizeof buf || is(p, "(") || is(p, ")"))
            return fail_at(p, k->op == S_SPHERE ? "'sphere' needs four numbers: x y z r"
                                                : "'box' needs six numbers: x0 x1 y0 y1 z0 z1");
        memcpy(buf, p->s + p->pos, p->len);
        buf[p->len] = '\0';
        g[i] = strtod(buf, &e);
        if (*e || e == buf || !isfinite(g[i]))
            return fail_at(p, "not a finite number");
        if (k->op == S_SPHERE && i == 3 && g[3] < 0.0)
            return fail_at(p, "the sphere's radius is negative");
        if (k->op == S_BOX && (i & 1) && g[i] < g[i - 1]) {
            char what[64];
            snprintf(what, sizeof what, "%s is below %s", box_names[i], box_names[i - 1]);
            return fail_at(p, what);
        }
    }
    next_token(p);
    return RBF_OK;
}

/* ------------------------------------------------------------------ parser */
static rbf_status parse_or(sel_parser *p, int *out);

static rbf_status parse_primary(sel_parser *p, int *out)
{
    const sel_keyword *k;
    rbf_status st;
    int node;
    if (is(p, "(")) {
        size_t open = p->pos;
        if (++p->depth > SEL_MAX_DEPTH)
            return fail_at(p, "nested more than 64 deep");
        next_token(p);
        if ((st = parse_or(p, out)) != RBF_OK)
            return st;
        if (!is(p, ")")) {
            char what[96];
            snprintf(what, sizeof what, "')' expected to close the '(' at character %zu",
                     open + 1);
            return fail_at(p, what);
        }
        p->depth--;
        next_token(p);
        return RBF_OK;
    }
    if (p->len == 0)
        return fail_at(p, "a selection keyword expected (docs/selections.md)");
    if (is(p, ")"))
        return fail_at(p, "')' without a '(' before it");
    if (!(k = keyword_of(p)))
        return fail_at(p, "unknown keyword; known: all name resname element chain segid "
                          "resid index type protein water ions sphere box, and or not ( )");
    if ((node = new_node(p, k->op)) < 0)
        return p->err->status;
    *out = node;
    if (k->kind == K_GEO)
        return add_numbers(p, k, (size_t)node);
    next_token(p);
    if (k->kind == K_NONE)
        return RBF_OK;
    if (ends_values(p)) {
        char what[64];
        snprintf(what, sizeof what, "'%s' needs at least one value", k->word);
        return fail_at(p, what);
    }
    while (!ends_values(p)) {
        if ((st = k->kind == K_STR ? add_pattern(p, (size_t)node)
                                   : add_range(p, (size_t)node)) != RBF_OK)
            return st;
        next_token(p);
    }
    return RBF_OK;
}

static rbf_status parse_not(sel_parser *p, int *out)
{
    rbf_status st;
    int child, node;
    if (!is(p, "not"))
        return parse_primary(p, out);
    if (++p->depth > SEL_MAX_DEPTH)
        return fail_at(p, "nested more than 64 deep");
    next_token(p);
    if ((st = parse_not(p, &child)) != RBF_OK)
        return st;
    p->depth--;
    if ((node = new_node(p, S_NOT)) < 0)
        return p->err->status;
    p->sel->nodes[node].a = child;
    *out = node;
    return RBF_OK;
}

/* and and or have one precedence and group from the left, as in MDAnalysis:
 * "a or b and c" is "(a or b) and c". */
static rbf_status parse_or(sel_parser *p, int *out)
{
    rbf_status st;
    int left, right, node, op;
    if ((st = parse_not(p, &left)) != RBF_OK)
        return st;
    while ((op = is(p, "and") ? S_AND : is(p, "or") ? S_OR : -1) >= 0) {
        next_token(p);
        if ((st = parse_not(p, &right)) != RBF_OK)
            return st;
        if ((node = new_node(p, op)) < 0)
            return p->err->status;
        p->sel->nodes[node].a = left;
        p->sel->nodes[node].b = right;
        left = node;
    }
    *out = left;
    return RBF_OK;
}

void rbf_selection_free(rbf_selection *sel)
{
    size_t i;
    if (!sel)
        return;
    for (i = 0; i < sel->n_patterns; i++)
        free(sel->patterns[i]);
    free(sel->patterns);
    free(sel->ranges);
    free(sel->nodes);
    free(sel);
}

rbf_status io_selection_compile(const char *text, rbf_selection **out, rbf_io_error *err)
{
    sel_parser p;
    rbf_status st;
    if (out)
        *out = NULL;
    if (!text || !out)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", text ? "out" : "text");
    memset(&p, 0, sizeof p);
    p.s = text;
    p.err = err;
    if (!(p.sel = (rbf_selection *)calloc(1, sizeof *p.sel)))
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for a selection");
    snprintf(p.sel->text, sizeof p.sel->text, "%s", text);
    next_token(&p);
    st = parse_or(&p, &p.sel->root);
    if (st == RBF_OK && p.len != 0)
        st = fail_at(&p, is(&p, ")") ? "')' without a '(' before it"
                                      : "'and' or 'or' expected between two selections");
    if (st != RBF_OK) {
        rbf_selection_free(p.sel);
        return st;
    }
    *out = p.sel;
    return RBF_OK;
}
