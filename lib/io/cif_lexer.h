/* The tokens of a CIF file (PDBx/mmCIF): data names, values (bare, quoted, or
 * ;-delimited text fields, whose content is skipped), loop_, data_ and the other
 * reserved words; # comments are skipped. Used by read_mmcif.c. */
#ifndef RBFVOL_CIF_LEXER_H
#define RBFVOL_CIF_LEXER_H

#include "io_internal.h"

enum { CIF_END = 0, CIF_TAG, CIF_VALUE, CIF_LOOP, CIF_DATA, CIF_OTHER, CIF_ERROR };

typedef struct cif_lexer {
    io_lines lr;
    rbf_io_error *err;
    rbf_status st;      /* why cif_next_token returned CIF_ERROR */
    int have_line;      /* lr.line holds a line not fully tokenized */
    size_t pos;         /* next character of lr.line */
} cif_lexer;

typedef struct cif_token {
    int kind;
    const char *s;      /* NUL-terminated; valid until the next token is read */
    int missing;        /* an unquoted ? or . */
    int text;           /* a ;-delimited text field (s is "") */
    unsigned long long line;
} cif_token;

/* Reads the next token into *t and returns its kind; CIF_ERROR has filled x->err
 * (x->st the status). A token's text lives in the current line: copy what must
 * outlive the next call. */
int cif_next_token(cif_lexer *x, cif_token *t);
/* 1 if s starts with prefix, ignoring case (CIF names and reserved words). */
int cif_starts_nocase(const char *s, const char *prefix);

#endif
