/* Element of an atom from its name and residue, for files without element
 * columns: PDB written by CHARMM/NAMD/GROMACS/Amber (left-justified names, no
 * columns 77-78) and GROMACS .gro. Rules, in order (as MDAnalysis' and VMD's
 * name tables do, with the residue deciding the ambiguous names):
 *  1. a standard residue (amino acids and their protonation variants, caps,
 *     nucleotides, water): the first letter of the name after leading digits.
 *     Such residues hold only H C N O S P, so "CA" (alpha carbon), "NE", "HG",
 *     "SG", "OG", "CD" are carbon, nitrogen, hydrogen, sulfur, oxygen, carbon;
 *  2. ion names (CHARMM SOD POT CLA CAL CES LIT RUB BAR CAD ZN2, Amber Na+ Cl-)
 *     and one-atom residues whose atom is named like the residue ("CA CA",
 *     "ZN ZN", "MG MG": calcium, zinc, magnesium);
 *  3. otherwise the PDB alignment: a blank or digit in the first of the four
 *     name columns puts a one-letter element in the second (" CA " carbon);
 *     a name starting in the first column is a two-letter element only when
 *     those letters are one that organic ligands carry (Cl, Br, Fe, Zn, ...):
 *     hydrogens "HG1", "HD2" and carbons "CD1" stay H and C. */
#include "io_internal.h"

#include <ctype.h>
#include <string.h>

static int in_list(const char *s, const char *const *list)
{
    for (; *list; list++)
        if (strcmp(s, *list) == 0)
            return 1;
    return 0;
}

static const char *const standard_residues[] = {
    /* amino acids, CHARMM/Amber/GROMACS protonation and disulfide variants */
    "ALA", "ARG", "ASN", "ASP", "CYS", "GLN", "GLU", "GLY", "HIS", "ILE", "LEU", "LYS",
    "MET", "PHE", "PRO", "SER", "THR", "TRP", "TYR", "VAL", "HSD", "HSE", "HSP", "HID",
    "HIE", "HIP", "HISA", "HISB", "HISH", "HISD", "HISE", "CYX", "CYM", "CYS2", "ASH",
    "GLH", "LYN", "LSN", "ASPP", "GLUP", "ARN", "NALA", "CALA",
    /* caps */
    "ACE", "NME", "NMA", "NH2", "CT3",
    /* nucleotides */
    "A", "C", "G", "U", "T", "DA", "DC", "DG", "DT", "DU", "RA", "RC", "RG", "RU", "ADE",
    "CYT", "GUA", "THY", "URA", "DA5", "DA3", "DC5", "DC3", "DG5", "DG3", "DT5", "DT3",
    "RA5", "RA3", "RC5", "RC3", "RG5", "RG3", "RU5", "RU3",
    /* water */
    "HOH", "WAT", "SOL", "H2O", "DOD", "TIP", "TIP3", "TIP4", "TIP5", "SPC", "T3P", "T4P",
    "T5P", "SPCE", NULL};

/* Ion atom names that are not element symbols. */
static const struct { const char *name; const char *element; } ion_names[] = {
    {"SOD", "Na"}, {"POT", "K"}, {"CLA", "Cl"}, {"CAL", "Ca"}, {"CES", "Cs"},
    {"LIT", "Li"}, {"RUB", "Rb"}, {"BAR", "Ba"}, {"CAD", "Cd"}, {"ZN2", "Zn"},
    {"IOD", "I"}, {"NA+", "Na"}, {"K+", "K"}, {"CL-", "Cl"}, {"LI+", "Li"},
    {"CS+", "Cs"}, {"RB+", "Rb"}, {"MG2+", "Mg"}, {"CA2+", "Ca"}, {"ZN2+", "Zn"},
    {"F-", "F"}, {"BR-", "Br"}, {"I-", "I"}, {NULL, NULL}};

/* Two-letter elements a ligand or cofactor name plausibly starts with. */
static const char *const ligand_elements[] = {"CL", "BR", "FE", "ZN", "MG", "MN", "CU",
                                              "NI", "SE", "SI", "AL", "AS", "PT", "AU",
                                              "AG", "LI", NULL};

/* "NA" and "NA+", "CL" and "CL-", "MG" and "MG2+": a residue named as its ion. */
static int same_but_charge(const char *letters, const char *res)
{
    size_t n = strlen(letters);
    return strncmp(letters, res, n) == 0 && res[n] && strspn(res + n, "0123456789+-") ==
                                                          strlen(res + n);
}

/* Upper-cases s into dst (at most size-1 chars) without blanks. */
static void upper_trim(const char *s, size_t len, char *dst, size_t size)
{
    size_t i, n = 0;
    for (i = 0; i < len && s[i]; i++)
        if (s[i] != ' ' && n + 1 < size)
            dst[n++] = (char)toupper((unsigned char)s[i]);
    dst[n] = '\0';
}

static const char *const water_residues[] = {"HOH", "WAT", "SOL", "H2O", "DOD", "TIP",
                                             "TIP3", "TIP4", "TIP5", "SPC", "T3P", "T4P",
                                             "T5P", "SPCE", "OH2", "HHO", "OHH", "TIP2",
                                             NULL};

int io_is_virtual_site(const char *name4, const char *residue)
{
    char name[8], res[8];
    const char *p;
    upper_trim(name4, 4, name, sizeof name);
    upper_trim(residue ? residue : "", residue ? strlen(residue) : 0, res, sizeof res);
    for (p = name; *p && isdigit((unsigned char)*p); p++)
        ;
    if (in_list(res, water_residues)) /* a water holds only O and H, or sites */
        return (*p && *p != 'O' && *p != 'H') || strcmp(p, "OM") == 0;
    return strncmp(p, "LP", 2) == 0 || strncmp(p, "EP", 2) == 0;
}

int io_element_from_name(const char *name4, const char *residue, char sym[3])
{
    char name[8], res[8], letters[8];
    const char *p;
    size_t i, n = 0;
    int z;
    upper_trim(name4, 4, name, sizeof name);
    upper_trim(residue ? residue : "", residue ? strlen(residue) : 0, res, sizeof res);
    sym[0] = sym[1] = sym[2] = '\0';
    for (p = name; *p && isdigit((unsigned char)*p); p++)
        ;
    for (; p[n] && isalpha((unsigned char)p[n]) && n + 1 < sizeof letters; n++)
        letters[n] = p[n];
    letters[n] = '\0';
    if (n == 0) {
        memcpy(sym, name, name[0] ? (name[1] ? 2 : 1) : 0);
        return 0;
    }
    if (in_list(res, standard_residues)) {
        sym[0] = letters[0];
        return rbf_element_from_symbol(sym, 1);
    }
    for (i = 0; ion_names[i].name; i++)
        if (strcmp(name, ion_names[i].name) == 0) {
            strcpy(sym, ion_names[i].element);
            return rbf_element_from_symbol(sym, strlen(sym));
        }
    if (n <= 2 && res[0] &&
        (strcmp(letters, res) == 0 || strcmp(name, res) == 0 || same_but_charge(letters, res)) &&
        (z = rbf_element_from_symbol(letters, n)) != 0) { /* one-atom ion residue */
        memcpy(sym, letters, n);
        return z;
    }
    if (name4[0] == ' ' || isdigit((unsigned char)name4[0]) || n == 1 ||
        (letters[0] == 'H' && strlen(name) == 4)) {
        sym[0] = letters[0];
        return rbf_element_from_symbol(sym, 1);
    }
    sym[0] = letters[0];
    sym[1] = letters[1];
    if (in_list(sym, ligand_elements))
        return rbf_element_from_symbol(sym, 2);
    sym[1] = '\0';
    return rbf_element_from_symbol(sym, 1);
}
