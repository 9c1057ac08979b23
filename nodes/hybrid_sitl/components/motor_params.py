"""The motor's parameters (``components.motor``): the whole set (``MotorParams``), where the
gas properties come from (``ThermoParams``, and ``build_table`` for the table they give),
the thrust-curve mode and the ACS thruster bank; frozen dataclasses checked in
``__post_init__`` (SI units)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from hybrid_sitl.models import acs_thruster as acs
from hybrid_sitl.models import chamber as chamber_model
from hybrid_sitl.models import grain as grain_model
from hybrid_sitl.models import ignition as ign
from hybrid_sitl.models import nozzle as nozzle_model
from hybrid_sitl.models import pressure_transducer as pt
from hybrid_sitl.models import propellants, thermochem
from hybrid_sitl.models.errors import ParameterError, require, require_positive

__all__ = ["SEA_LEVEL_PA", "AcsBankParams", "MotorParams", "ThermoParams", "ThrustCurveParams",
           "build_table"]

SEA_LEVEL_PA = 101325.0


@dataclass(frozen=True, slots=True)
class ThermoParams:
    """Where the gas properties come from."""

    source: Literal["cea", "table"] = "cea"
    propellant: str = "n2o_paraffin"
    nozzle_flow: thermochem.NozzleFlow = "equilibrium"
    of_min: float = 0.5
    of_max: float = 15.0
    of_points: int = 59
    pc_min_pa: float = 0.05e5
    pc_max_pa: float = 100.0e5
    pc_points: int = 15
    table_of_ratio: tuple[float, ...] = ()
    table_c_star_m_s: tuple[float, ...] = ()
    table_gamma: tuple[float, ...] = ()
    table_molar_mass_kg_mol: float = 0.023

    def __post_init__(self) -> None:
        if self.source == "cea":
            propellants.pair(self.propellant)
        else:
            require(len(self.table_of_ratio) >= 4, "table_of_ratio", self.table_of_ratio,
                    "needs at least 4 points with source 'table'")
            try:
                thermochem.CstarGammaTable(self.table_of_ratio, self.table_c_star_m_s,
                                           self.table_gamma, self.table_molar_mass_kg_mol)
            except ParameterError as exc:
                name = exc.param if exc.param.startswith("table_") else f"table_{exc.param}"
                raise ParameterError(name, exc.value, exc.allowed) from None

    def grid(self) -> thermochem.GridSpec:
        return thermochem.GridSpec(self.of_min, self.of_max, self.of_points, self.pc_min_pa,
                                   self.pc_max_pa, self.pc_points)


@dataclass(frozen=True, slots=True)
class ThrustCurveParams:
    """Thrust-curve mode: the curve file and (for CSV) its propellant mass."""

    file: str = ""
    propellant_mass_kg: float = 0.0


@dataclass(frozen=True, slots=True)
class AcsBankParams:
    """``count`` identical ACS thrusters (0: none, an empty state is still published)."""

    count: int = 0
    thruster: acs.ThrusterParams = field(default_factory=acs.ThrusterParams)

    def __post_init__(self) -> None:
        require(0 <= self.count <= 32, "count", self.count, "must be in [0, 32]")


@dataclass(frozen=True, slots=True)
class MotorParams:
    """All motor parameters (``ros__parameters`` of the motor node)."""

    mode: Literal["chamber", "thrust_curve"] = "chamber"
    grain: grain_model.GrainParams | None = None
    nozzle: nozzle_model.NozzleParams | None = None
    chamber: chamber_model.ChamberParams = field(default_factory=chamber_model.ChamberParams)
    ignition: ign.GrainIgnitionParams = field(default_factory=ign.GrainIgnitionParams)
    thermo: ThermoParams = field(default_factory=ThermoParams)
    thrust_curve: ThrustCurveParams = field(default_factory=ThrustCurveParams)
    acs: AcsBankParams = field(default_factory=AcsBankParams)
    chamber_pressure_sensor: pt.TransducerParams = field(default_factory=pt.TransducerParams)
    default_ambient_pressure_pa: float = SEA_LEVEL_PA
    max_substep_s: float = 2.0e-2
    min_substep_s: float = 1.0e-5
    substep_tolerance: float = 2.0e-4
    step_s: float = 0.005

    def __post_init__(self) -> None:
        require_positive("step_s", self.step_s)
        require(1e-6 <= self.max_substep_s <= 0.1, "max_substep_s", self.max_substep_s,
                "must be in [1e-6, 0.1]")
        require(1e-7 <= self.min_substep_s <= self.max_substep_s, "min_substep_s",
                self.min_substep_s, "must be in [1e-7, max_substep_s]")
        require(0.0 <= self.substep_tolerance <= 0.1, "substep_tolerance",
                self.substep_tolerance, "must be in [0, 0.1] (0: fixed substeps)")
        require_positive("default_ambient_pressure_pa", self.default_ambient_pressure_pa)
        if self.mode == "chamber":
            require(self.grain is not None, "grain", None, "required in chamber mode")
            require(self.nozzle is not None, "nozzle", None, "required in chamber mode")
        else:
            require(bool(self.thrust_curve.file), "thrust_curve.file", self.thrust_curve.file,
                    "required in thrust_curve mode")


def build_table(params: MotorParams) -> thermochem.ThermoTable:
    """The thermochemistry table the motor uses (CEA, cached on disk, or the user table)."""
    th = params.thermo
    if th.source == "table":
        return thermochem.CstarGammaTable(th.table_of_ratio, th.table_c_star_m_s,
                                          th.table_gamma, th.table_molar_mass_kg_mol)
    assert params.nozzle is not None
    return thermochem.build_cea_table(propellants.pair(th.propellant),
                                      params.nozzle.expansion_ratio, th.nozzle_flow, th.grid())
