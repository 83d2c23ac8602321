/* Element tables. Covalent radii: B. Cordero et al., "Covalent radii revisited",
 * Dalton Trans. 2008, 2832-2838 (Z 1-96; carbon sp3, Mn/Fe/Co low spin).
 * Van der Waals radii: A. Bondi, J. Phys. Chem. 1964, 68, 441-451 where Bondi gives
 * one, else S. Alvarez, "A cartography of the van der Waals territories", Dalton
 * Trans. 2013, 42, 8617-8636. Bondi first because visualisers (VMD, Jmol) use it,
 * so pictures match what users know. Regenerate with gen_tables.py. */
#include "io_internal.h"

#include <ctype.h>
#include <string.h>

#include "element_table.h"

int rbf_element_from_symbol(const char *symbol, size_t len)
{
    char s[4];
    size_t i;
    int z;
    if (!symbol || len == 0 || len > 3)
        return 0;
    if (isdigit((unsigned char)symbol[0])) {
        /* Atomic numbers, as some XYZ writers use them instead of symbols. */
        z = 0;
        for (i = 0; i < len; i++) {
            if (!isdigit((unsigned char)symbol[i]))
                return 0;
            z = z * 10 + (symbol[i] - '0');
        }
        return z < RBF_IO_NUM_ELEMENTS ? z : 0;
    }
    for (i = 0; i < len; i++) {
        if (!isalpha((unsigned char)symbol[i]))
            return 0;
        s[i] = (char)(i == 0 ? toupper((unsigned char)symbol[i])
                             : tolower((unsigned char)symbol[i]));
    }
    s[len] = '\0';
    for (z = 1; z < RBF_IO_NUM_ELEMENTS; z++)
        if (strcmp(rbf_element_rows[z].symbol, s) == 0)
            return z;
    /* Deuterium and tritium are hydrogen for radii and fields. */
    if (strcmp(s, "D") == 0 || strcmp(s, "T") == 0)
        return 1;
    return 0;
}

const char *rbf_element_symbol(int z)
{
    return (z > 0 && z < RBF_IO_NUM_ELEMENTS) ? rbf_element_rows[z].symbol : "X";
}

float rbf_element_covalent_radius(int z)
{
    return (z > 0 && z < RBF_IO_NUM_ELEMENTS) ? rbf_element_rows[z].covalent : 0.0f;
}

float rbf_element_vdw_radius(int z)
{
    return (z > 0 && z < RBF_IO_NUM_ELEMENTS) ? rbf_element_rows[z].vdw : 0.0f;
}
