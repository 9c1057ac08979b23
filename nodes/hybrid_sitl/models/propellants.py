"""Reactant definitions of the four propellant pairs the motor knows (pure data, no CEA import).

Each pair is an oxidiser and a fuel blend, each a tuple of :class:`Ingredient` (mass fractions
within the oxidiser or the fuel). An ingredient is either a NASA CEA ``thermo.lib`` species
(``cea_name``) or a custom reactant card (``formula``, molar mass, enthalpy of formation).

Sources (REFERENCES.md "Thermochemistry", checked there with the ``cea`` package 3.3.4):
- Liquid N2O is not in the CEA library: the gas ``N2O`` is used with an enthalpy shift; the
  saturated liquid at 293 K is h_f,gas - 254.2 kJ/kg (CoolProp enthalpy of vaporisation).
- HTPB card C7.3165 H10.3360 O0.1063, +1200 cal/mol; ABS card C3.85 H4.85 N0.43, +62.7 kJ/mol.
- HRPC paraffin grain: 97 % paraffin wax, 3 % charcoal (carbon ``C(gr)``), HRPC section 4.
- Stanford / HRPC SSRP grain: paraffin with 40 % aluminium by mass (``AL(cr)``).
- LOX: ``O2(L)`` at its normal boiling point 90.17 K.
"""

from __future__ import annotations

from dataclasses import dataclass

from hybrid_sitl.models.errors import ParameterError, require, require_positive

__all__ = ["Ingredient", "PropellantPair", "PAIRS", "pair", "HTPB", "ABS",
           "LIQUID_N2O_ENTHALPY_SHIFT_J_KG"]

# Standard atomic weights [g/mol] of the elements the cards use.
ATOMIC_WEIGHT_G_MOL = {"C": 12.011, "H": 1.008, "O": 15.999, "N": 14.007}
LIQUID_N2O_ENTHALPY_SHIFT_J_KG = -254.2e3
STANDARD_TEMPERATURE_K = 298.15


@dataclass(frozen=True, slots=True)
class Ingredient:
    """One reactant of an oxidiser or a fuel blend.

    ``cea_name``: a species of CEA's thermo.lib, or a free name when ``formula`` is given.
    ``formula``: element counts ``(("C", 7.3165), ...)`` of a custom card, else empty.
    ``enthalpy_j_mol``: enthalpy of formation of a custom card at ``temperature_k``.
    ``enthalpy_shift_j_kg``: added to the species' enthalpy (e.g. liquid N2O from the gas).
    """

    cea_name: str
    mass_fraction: float = 1.0
    temperature_k: float = STANDARD_TEMPERATURE_K
    formula: tuple[tuple[str, float], ...] = ()
    enthalpy_j_mol: float = 0.0
    enthalpy_shift_j_kg: float = 0.0

    def __post_init__(self) -> None:
        require(bool(self.cea_name), "cea_name", self.cea_name, "must be a non-empty name")
        require(0.0 < self.mass_fraction <= 1.0, "mass_fraction", self.mass_fraction,
                "must be in (0, 1]")
        require_positive("temperature_k", self.temperature_k)
        for element, count in self.formula:
            require(element in ATOMIC_WEIGHT_G_MOL, "formula", element,
                    f"element must be one of {', '.join(ATOMIC_WEIGHT_G_MOL)}")
            require_positive(f"formula.{element}", count)

    @property
    def molecular_weight_g_mol(self) -> float:
        """Molar mass of a custom card [g/mol] (0 for a library species)."""
        return sum(ATOMIC_WEIGHT_G_MOL[e] * c for e, c in self.formula)


@dataclass(frozen=True, slots=True)
class PropellantPair:
    """An oxidiser and a fuel blend (mass fractions within each sum to 1)."""

    name: str
    oxidiser: tuple[Ingredient, ...]
    fuel: tuple[Ingredient, ...]

    def __post_init__(self) -> None:
        for side, parts in (("oxidiser", self.oxidiser), ("fuel", self.fuel)):
            require(len(parts) > 0, side, parts, "needs at least one ingredient")
            total = sum(p.mass_fraction for p in parts)
            require(abs(total - 1.0) < 1e-9, f"{side}.mass_fraction", total, "must sum to 1")

    def cache_key(self) -> str:
        """A stable text form of every input that changes the thermochemistry."""
        return repr((self.name, self.oxidiser, self.fuel))


def _n2o_liquid() -> Ingredient:
    return Ingredient("N2O", enthalpy_shift_j_kg=LIQUID_N2O_ENTHALPY_SHIFT_J_KG)


HTPB = Ingredient("HTPB", formula=(("C", 7.3165), ("H", 10.3360), ("O", 0.1063)),
                  enthalpy_j_mol=1200.0 * 4.184)
ABS = Ingredient("ABS", formula=(("C", 3.85), ("H", 4.85), ("N", 0.43)),
                 enthalpy_j_mol=62.7e3)

PAIRS: dict[str, PropellantPair] = {
    "n2o_paraffin": PropellantPair(
        "n2o_paraffin", (_n2o_liquid(),),
        (Ingredient("Paraffin", 0.97), Ingredient("C(gr)", 0.03))),
    "n2o_al_paraffin": PropellantPair(
        "n2o_al_paraffin", (_n2o_liquid(),),
        (Ingredient("Paraffin", 0.60), Ingredient("AL(cr)", 0.40))),
    "gox_abs": PropellantPair("gox_abs", (Ingredient("O2"),), (ABS,)),
    "lox_htpb": PropellantPair("lox_htpb", (Ingredient("O2(L)", temperature_k=90.17),), (HTPB,)),
}


def pair(name: str) -> PropellantPair:
    """The propellant pair called ``name``; ParameterError lists the known ones."""
    try:
        return PAIRS[name]
    except KeyError:
        raise ParameterError("propellant", name, f"must be one of {', '.join(PAIRS)}") from None
