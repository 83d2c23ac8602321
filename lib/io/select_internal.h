/* What the selection parser (lib/io/select_parse.c) hands the evaluator
 * (lib/io/select.c): the compiled selection, an array of nodes. */
#ifndef RBF_IO_SELECT_INTERNAL_H
#define RBF_IO_SELECT_INTERNAL_H
#include "io_internal.h"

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
/* The first keyword spelling operator op ("?" for none), for messages. */
const char *io_selection_keyword(int op);

/* The parser's entry, io_selection_compile, is in io_internal.h. */

#endif
