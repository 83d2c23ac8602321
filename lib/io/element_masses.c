/* The element of a mass, for LAMMPS data files whose Masses rows carry no labels
 * (CHARMM, AMBER and OPLS conversions: 1.008, 12.011, 15.9994, 22.98977 ...).
 * Weights: IUPAC standard atomic weights (2021), abridged, for the elements force
 * fields hold (Z 1-56, and a few heavy metals). A mass matches an element within
 * 0.015 u (0.02 % above 75 u), wide enough for every force field's rounding (AMBER
 * 16.00 for O, CHARMM 65.37 for Zn) and narrow enough to refuse united atoms (CH2
 * 14.027 is not N 14.007) and repartitioned hydrogens (3.024); a mass two elements
 * share within it (none in this table) would be refused too. */
#include "io_internal.h"

#include <math.h>

static const struct { int z; double weight; } weights[] = {
    {1, 1.008},     {2, 4.0026},    {3, 6.94},      {4, 9.0122},    {5, 10.81},
    {6, 12.011},    {7, 14.007},    {8, 15.999},    {9, 18.998},    {10, 20.180},
    {11, 22.990},   {12, 24.305},   {13, 26.982},   {14, 28.085},   {15, 30.974},
    {16, 32.06},    {17, 35.45},    {18, 39.948},   {19, 39.098},   {20, 40.078},
    {21, 44.956},   {22, 47.867},   {23, 50.942},   {24, 51.996},   {25, 54.938},
    {26, 55.845},   {27, 58.933},   {28, 58.693},   {29, 63.546},   {30, 65.38},
    {31, 69.723},   {32, 72.630},   {33, 74.922},   {34, 78.971},   {35, 79.904},
    {36, 83.798},   {37, 85.468},   {38, 87.62},    {39, 88.906},   {40, 91.224},
    {41, 92.906},   {42, 95.95},    {44, 101.07},   {45, 102.906},  {46, 106.42},
    {47, 107.868},  {48, 112.414},  {49, 114.818},  {50, 118.710},  {51, 121.760},
    {52, 127.60},   {53, 126.904},  {54, 131.293},  {55, 132.905},  {56, 137.327},
    {57, 138.905},  {74, 183.84},   {78, 195.084},  {79, 196.967},  {80, 200.592},
    {82, 207.2}};

int io_element_from_mass(double m)
{
    size_t i;
    int z = 0;
    const double tol = m > 75.0 ? 2e-4 * m : 0.015;
    if (!(m > 0.0))
        return 0;
    for (i = 0; i < sizeof weights / sizeof weights[0]; i++)
        if (fabs(weights[i].weight - m) <= tol) {
            if (z)
                return 0; /* two elements: not a guess to make */
            z = weights[i].z;
        }
    return z;
}
