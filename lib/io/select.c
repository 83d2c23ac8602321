/* Selections (docs/selections.md): the text is split into words and parentheses,
 * parsed by recursive descent (and/or < not < primary) into a small array of
 * nodes, and evaluated per particle against its labels and position. Every
 * error names the character position and the token, so a user can fix the text. */
#include "io_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SEL_MAX_DEPTH 64 /* nesting of parentheses and nots: bounds the parser's recursion */
#define SEL_MAX_NODES 10000 /* terms and operators: bounds the evaluator's recursion */

enum sel_op {
    S_ALL, S_NOT, S_AND, S_OR,
    S_NAME, S_RESNAME, S_ELEMENT, S_CHAIN, S_SEGID, /* string patterns */
    S_RESID, S_INDEX, S_TYPE,                       /* integer ranges */
    S_PROTEIN, S_WATER, S_IONS,                     /* residue-name sets */
    S_SPHERE, S_BOX                                 /* regions */
};
enum sel_kind { K_NONE, K_STR, K_INT, K_GEO };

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

/* MDAnalysis 2.11's ProteinSelection.prot_res (CHARMM, OPLS-AA, GROMOS, AMBER names). */
static const char *const protein_res[] = {
    "ALA", "ARG", "ASN", "ASP", "CYS", "GLN", "GLU", "GLY", "HSD", "HSE", "HSP", "ILE",
    "LEU", "LYS", "MET", "PHE", "PRO", "SER", "THR", "TRP", "TYR", "VAL", "ALAD", "HIS",
    "MSE", "ARGN", "ASPH", "CYS2", "CYSH", "QLN", "PGLU", "GLUH", "HIS1", "HISD", "HISE",
    "HISH", "LYSH", "ASN1", "CYS1", "HISA", "HISB", "HIS2", "HID", "HIE", "HIP", "ORN",
    "DAB", "LYN", "HYP", "CYM", "CYX", "ASH", "GLH", "ACE", "NME", "NALA", "NGLY", "NSER",
    "NTHR", "NLEU", "NILE", "NVAL", "NASN", "NGLN", "NARG", "NHID", "NHIE", "NHIP", "NTRP",
    "NPHE", "NTYR", "NGLU", "NASP", "NLYS", "NPRO", "NCYS", "NCYX", "NMET", "CALA", "CGLY",
    "CSER", "CTHR", "CLEU", "CILE", "CVAL", "CASF", "CASN", "CGLN", "CARG", "CHID", "CHIE",
    "CHIP", "CTRP", "CPHE", "CTYR", "CGLU", "CASP", "CLYS", "CPRO", "CCYS", "CCYX", "CMET",
    "CME", "ASF", NULL};
/* MDAnalysis 2.11's WaterSelection.water_res. */
static const char *const water_res[] = {"H2O", "HOH", "OH2", "HHO", "OHH", "T3P", "T4P",
                                        "T5P", "SOL", "WAT", "TIP", "TIP2", "TIP3", "TIP4",
                                        NULL};
/* Ours (MDAnalysis has no ions keyword): monatomic ions as GROMACS, CHARMM, AMBER and
 * the PDB name them. */
static const char *const ion_res[] = {
    "NA", "NA+", "Na+", "SOD", "K", "K+", "POT", "CL", "CL-", "Cl-", "CLA", "MG", "MG2",
    "Mg+", "CA", "CA2", "CAL", "Ca+", "ZN", "ZN2", "Zn+", "LI", "LI+", "Li+", "LIT", "RB",
    "RB+", "Rb+", "CS", "CS+", "Cs+", "CES", "F", "F-", "BR", "BR-", "Br-", "IOD", "I-",
    "BA", "BAR", "CD", "CD2", "MN", "FE2", "FE", "CO", "NI", "CU", "CU1", NULL};

typedef struct sel_node {
    int op;
    int a, b;            /* children: NOT a; AND, OR a and b */
    size_t first, count; /* its patterns or ranges */
    double geo[6];       /* sphere x y z r; box x0 x1 y0 y1 z0 z1 */
} sel_node;

typedef struct sel_range {
    long long lo, hi;
} sel_range;

struct rbf_selection {
    sel_node *nodes;
    size_t n_nodes;
    char **patterns;
    size_t n_patterns;
    sel_range *ranges;
    size_t n_ranges;
    int root;
    char text[64]; /* the start of the text, for messages */
};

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

/* -------------------------------------------------------------- evaluation */
/* Glob match of * and ? (case-insensitive when nocase), greedy with one backtrack
 * point, linear in practice. */
static int glob(const char *pat, const char *s, int nocase)
{
    const char *star = NULL, *resume = NULL;
    while (*s) {
        if (*pat == '*') {
            star = pat++;
            resume = s;
        } else if (*pat == '?' || *pat == *s ||
                   (nocase && *pat && tolower((unsigned char)*pat) == tolower((unsigned char)*s))) {
            pat++;
            s++;
        } else if (star) {
            pat = star + 1;
            s = ++resume;
        } else {
            return 0;
        }
    }
    while (*pat == '*')
        pat++;
    return *pat == '\0';
}

static int in_set(const char *const *set, const char *resname)
{
    for (; *set; set++)
        if (strcmp(*set, resname) == 0)
            return 1;
    return 0;
}

static double position(const rbf_particle_data *d, size_t i, int k)
{
    return d->xyz64 ? d->xyz64[3 * i + (size_t)k] : (double)d->xyz[3 * i + (size_t)k];
}

static const char *label_string(const rbf_atom_label *l, int op)
{
    switch (op) {
    case S_NAME: return l->name;
    case S_RESNAME: return l->resname;
    case S_CHAIN: return l->chain;
    case S_SEGID: return l->segid;
    default: return rbf_element_symbol(l->z);
    }
}

static int matches(const rbf_selection *s, int node, const rbf_particle_data *d, size_t i)
{
    const sel_node *n = &s->nodes[node];
    const rbf_atom_label *l = d->labels ? &d->labels[i] : NULL;
    size_t k;
    long long v;
    switch (n->op) {
    case S_ALL: return 1;
    case S_NOT: return !matches(s, n->a, d, i);
    case S_AND: return matches(s, n->a, d, i) && matches(s, n->b, d, i);
    case S_OR: return matches(s, n->a, d, i) || matches(s, n->b, d, i);
    case S_NAME: case S_RESNAME: case S_ELEMENT: case S_CHAIN: case S_SEGID:
        if (n->op == S_ELEMENT && l->z == 0)
            return 0;
        for (k = 0; k < n->count; k++)
            if (glob(s->patterns[n->first + k], label_string(l, n->op), n->op == S_ELEMENT))
                return 1;
        return 0;
    case S_RESID: case S_INDEX: case S_TYPE:
        v = n->op == S_RESID ? (long long)l->resid
            : n->op == S_TYPE ? (long long)l->type
            : l ? (long long)l->index : (long long)i;
        for (k = 0; k < n->count; k++)
            if (v >= s->ranges[n->first + k].lo && v <= s->ranges[n->first + k].hi)
                return 1;
        return 0;
    case S_PROTEIN: return in_set(protein_res, l->resname);
    case S_WATER: return in_set(water_res, l->resname);
    case S_IONS: return in_set(ion_res, l->resname);
    case S_SPHERE: {
        double r2 = 0.0;
        int a;
        for (a = 0; a < 3; a++) {
            double t = position(d, i, a) - n->geo[a];
            r2 += t * t;
        }
        return r2 <= n->geo[3] * n->geo[3];
    }
    default: { /* S_BOX */
        int a;
        for (a = 0; a < 3; a++) {
            double x = position(d, i, a);
            if (!(x >= n->geo[2 * a] && x <= n->geo[2 * a + 1]))
                return 0;
        }
        return 1;
    }
    }
}

/* Whether some particle has the label field a keyword reads; index and the regions
 * need none. */
static int data_has(const rbf_particle_data *d, int op)
{
    size_t i;
    if (op == S_ALL || op == S_NOT || op == S_AND || op == S_OR || op == S_INDEX ||
        op == S_SPHERE || op == S_BOX)
        return 1;
    if (!d->labels)
        return 0;
    for (i = 0; i < d->n; i++) {
        const rbf_atom_label *l = &d->labels[i];
        if ((op == S_ELEMENT && l->z) || (op == S_TYPE && l->type) ||
            (op == S_RESID && (l->resid || l->resname[0])) ||
            (op == S_CHAIN && l->chain[0]) || (op == S_SEGID && l->segid[0]) ||
            (op == S_NAME && l->name[0]) ||
            ((op == S_RESNAME || op >= S_PROTEIN) && l->resname[0]))
            return 1;
    }
    return 0;
}

static const char *what_needed(int op)
{
    switch (op) {
    case S_NAME: return "atom names";
    case S_ELEMENT: return "elements";
    case S_CHAIN: return "chain identifiers";
    case S_SEGID: return "segment ids";
    case S_RESID: return "residue numbers";
    case S_TYPE: return "atom types";
    default: return "residue names";
    }
}

static rbf_status match(const rbf_selection *sel, const rbf_particle_data *data,
                        unsigned char *mask, size_t *count, rbf_io_error *err)
{
    size_t i, c = 0;
    if (count)
        *count = 0;
    if (!sel || !data || !mask || !count)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL",
                       !sel ? "sel" : !data ? "data" : !mask ? "mask" : "count");
    for (i = 0; i < sel->n_nodes; i++)
        if (!data_has(data, sel->nodes[i].op)) {
            size_t k;
            const char *word = "?";
            for (k = 0; k < sizeof keywords / sizeof keywords[0]; k++)
                if (keywords[k].op == sel->nodes[i].op) {
                    word = keywords[k].word;
                    break;
                }
            return io_fail(err, RBF_IO_ERR_SELECTION, 0,
                           "selection '%s': '%s' needs %s, and no particle of this %s data "
                           "has them (docs/selections.md lists what each format has)",
                           sel->text, word, what_needed(sel->nodes[i].op),
                           rbf_format_name(data->format));
        }
    for (i = 0; i < data->n; i++)
        c += mask[i] = (unsigned char)matches(sel, sel->root, data, i);
    *count = c;
    return RBF_OK;
}

/* Moves the kept rows of an array of n rows of `row` bytes to its front. */
static void compact(void *a, size_t row, const unsigned char *mask, size_t n)
{
    unsigned char *b = (unsigned char *)a;
    size_t i, j = 0;
    if (!b)
        return;
    for (i = 0; i < n; i++)
        if (mask[i]) {
            if (i != j)
                memmove(b + j * row, b + i * row, row);
            j++;
        }
}

static rbf_status apply(const rbf_selection *sel, rbf_particle_data *data, rbf_io_error *err)
{
    unsigned char *mask;
    size_t count;
    rbf_status st;
    if (!sel || !data)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", sel ? "data" : "sel");
    if (data->n == 0)
        return io_fail(err, RBF_ERR_NO_PARTICLES, 0, "the data holds no particles");
    if (!(mask = (unsigned char *)malloc(data->n)))
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for a selection mask");
    if ((st = match(sel, data, mask, &count, err)) == RBF_OK && count == 0)
        st = io_fail(err, RBF_IO_ERR_SELECTION, 0,
                     "selection '%s' selects none of the %zu particles", sel->text, data->n);
    if (st == RBF_OK && count < data->n) {
        compact(data->xyz, 3 * sizeof(float), mask, data->n);
        compact(data->xyz64, 3 * sizeof(double), mask, data->n);
        compact(data->radius, sizeof(float), mask, data->n);
        compact(data->value, sizeof(float), mask, data->n);
        compact(data->field, sizeof(uint32_t), mask, data->n);
        compact(data->attribute, sizeof(float), mask, data->n);
        compact(data->labels, sizeof(rbf_atom_label), mask, data->n);
        data->n = count;
    }
    free(mask);
    return st;
}

/* The public calls start a fresh error record; the readers' own use keeps the file name. */
static rbf_status do_selection_compile(const char *text, rbf_selection **out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err)
        err = &scratch;
    io_error_reset(err, NULL);
    return io_selection_compile(text, out, err);
}

static rbf_status do_selection_match(const rbf_selection *sel, const rbf_particle_data *data,
                                     unsigned char *mask, size_t *count, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err)
        err = &scratch;
    io_error_reset(err, NULL);
    return match(sel, data, mask, count, err);
}

static rbf_status do_selection_apply(const rbf_selection *sel, rbf_particle_data *data,
                                     rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err)
        err = &scratch;
    io_error_reset(err, NULL);
    return apply(sel, data, err);
}

rbf_status io_apply_select(const rbf_read_options *opt, rbf_particle_data *out,
                           rbf_io_error *err)
{
    rbf_selection *sel;
    rbf_status st;
    if (!opt->select)
        return RBF_OK;
    if ((st = io_selection_compile(opt->select, &sel, err)) != RBF_OK)
        return st;
    st = apply(sel, out, err);
    rbf_selection_free(sel);
    if (st == RBF_OK && !opt->keep_labels) { /* asked only for the selection */
        free(out->labels);
        out->labels = NULL;
    }
    return st;
}

/* The public entry points: each failure also becomes the thread's last error
 * (rbf_last_error), worded as err says it (io_report, lib/io/io_error.c). */

rbf_status rbf_selection_compile(const char *text, rbf_selection **out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_selection_compile(text, out, err), "rbf_selection_compile");
}

rbf_status rbf_selection_match(const rbf_selection *sel, const rbf_particle_data *data,
                               unsigned char *mask, size_t *count, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_selection_match(sel, data, mask, count, err), "rbf_selection_match");
}

rbf_status rbf_selection_apply(const rbf_selection *sel, rbf_particle_data *data,
                               rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_selection_apply(sel, data, err), "rbf_selection_apply");
}
