"""The LAMMPS deck of one shear-flow run: homogeneous compression to phi,
then simple shear with Lees-Edwards boundaries, Eq. 7's stress sampled."""

from dataclasses import dataclass

from powderbed.dem.checkpoint import Segment
from powderbed.dem.guard import Guard
from powderbed.dem.scene import Scene, common_commands, fmt
from powderbed.dem.shear.bonds import BondModel


def stress_commands(shear_rate: float) -> list[str]:
    """Eq. 7 as LAMMPS variables, sigma = (sum over contacts of r_pq F_pq +
    sum over rods of m_p v'_p v'_p) / V, compressive positive.

    Collisional part: with X_p a rod's centre of mass and x_i its spheres,
    r_pq = (x_i - x_j) + (X_p - x_i) - (X_q - x_j), so the sum over contacts
    is the spheres' pair virial plus sum_i (X_p - x_i) f_i^pair; the bonds
    inside a rod sum to zero force, which turns that into LAMMPS's whole
    virial (pair + bond) plus sum_i (X_p - x_i) f_i with f_i the total force.
    Kinetic part: v'_p is the rod's velocity about the imposed profile
    u_x = gamma-dot (y - ylo), the mass-weighted mean of its spheres'
    v_i - u(y_i) (the same in every periodic image, unlike v_i).
    LAMMPS's own pressure with the streaming velocity removed (temp/deform)
    is recorded beside it: for single spheres the two are the same.
    """
    gd = fmt(shear_rate)
    components = [
        ("xx", 1, 1),
        ("yy", 2, 2),
        ("zz", 3, 3),
        ("xy", 1, 2),
        ("xz", 1, 3),
        ("yz", 2, 3),
    ]
    axes = {1: "x", 2: "y", 3: "z"}
    lines = [
        "compute rod all chunk/atom molecule",
        "compute unwrapped all property/atom xu yu zu",
        "compute com all com/chunk rod",
        "compute com_at all chunk/spread/atom rod c_com[*]",
        "variable m atom mass",
        f"variable px atom mass*(vx-{gd}*(y-ylo))",
        "variable py atom mass*vy",
        "variable pz atom mass*vz",
        "compute momentum all reduce/chunk rod sum v_m v_px v_py v_pz",
        "compute momentum_at all chunk/spread/atom rod c_momentum[*]",
    ]
    for i, ax in axes.items():
        lines += [
            f"variable v{ax} atom c_momentum_at[{i + 1}]/c_momentum_at[1]",
            f"variable d{ax} atom c_com_at[{i}]-c_unwrapped[{i}]",
        ]
    sums = []
    for name, a, b in components:
        lines += [
            f"variable k_{name} atom mass*v_v{axes[a]}*v_v{axes[b]}",
            f"variable a_{name} atom v_d{axes[a]}*f{axes[b]}",
        ]
        sums += [f"v_k_{name}", f"v_a_{name}"]
    lines += [
        f"compute sums all reduce sum {' '.join(sums)}",
        "compute virial all pressure NULL virial",
        "compute streaming all temp/deform",
        "compute lammps_pressure all pressure streaming",
    ]
    for k, (name, _, _) in enumerate(components):
        lines += [
            f"variable coll_{name} equal c_virial[{k + 1}]+c_sums[{2 * k + 2}]/vol",
            f"variable kin_{name} equal c_sums[{2 * k + 1}]/vol",
        ]
    return lines


STRESS_COLUMNS = [
    *(f"{part}_{c}" for part in ("coll", "kin") for c in ("xx", "yy", "zz", "xy", "xz", "yz")),
    *(f"lammps_{c}" for c in ("xx", "yy", "zz", "xy", "xz", "yz")),
]


# the assembly's data file, beside the run's deck
ASSEMBLY_DATA = "assembly.data"


@dataclass(frozen=True)
class ShearPlan:
    """The numbers of one shear-flow run, from its phi, rate and lattice."""

    bonds: BondModel
    body_masses: list[float]  # kg, of a rod of each type
    sphere_counts: list[int]  # spheres of a rod of each type
    timestep: float  # s
    box: float  # m, the side of the compressed cube
    compression_steps: int
    shear_steps: int
    shear_rate: float  # 1/s
    sample_every: int  # steps between stress samples

    @property
    def last(self) -> int:
        return self.compression_steps + self.shear_steps


def shear_deck(
    scene: Scene,
    plan: ShearPlan,
    segment: Segment,
    stress_file: str,
    guard: Guard,
) -> str:
    """One segment of a run that compresses the lattice homogeneously to a
    cube of side `plan.box` (steps 0 to `plan.compression_steps`), then shears it at
    `plan.shear_rate` with Lees-Edwards boundaries (to `segment.last`), writing
    Eq. 7's stress (and LAMMPS's pressure) every `plan.sample_every` steps to
    `stress_file`. A segment after the first starts from its checkpoint,
    which holds the bonds' reference state (so their style is not set again)
    and the deformation so far."""
    cols = " ".join(
        f"v_{part}_{c}" for part in ("coll", "kin") for c in ("xx", "yy", "zz", "xy", "xz", "yz")
    )
    contact, box, rate = scene.contact, plan.box, plan.shear_rate
    compression_steps, sample_every = plan.compression_steps, plan.sample_every
    lines = ["# powderbed shear flow: bonded rods, fully periodic, no gravity, no walls"]
    if segment.restart is None:
        lines += [
            "units si",
            "atom_style bpm/sphere",
            "atom_modify map array",
            "boundary p p p",
            "newton off",
            # bonded spheres do not touch each other (what bpm/rotational
            # requires); nor do the other spheres of one rod
            "special_bonds lj 0 1 1 coul 1 1 1",
            f"read_data {ASSEMBLY_DATA}",
        ]
    else:
        lines.append(f"read_restart {segment.restart}")
    lines += [
        "neigh_modify exclude molecule/intra all",
        *contact.bonded_body_pair_commands(plan.body_masses),
    ]
    # bodies of one sphere have no bonds, nor a bond style
    if segment.restart is None and max(plan.sphere_counts) > 1:
        lines += ["bond_style bpm/rotational break no smooth no"] + [
            f"bond_coeff {k + 1} {plan.bonds.coefficients(contact.k_n, m / n, scene.diameter)}"
            for k, (m, n) in enumerate(zip(plan.body_masses, plan.sphere_counts))
        ]
    lines += [
        # the spheres' own reach is the ghost cutoff: bonded rods need no more
        *common_commands(scene, plan.timestep, comm_cutoff=None),
        "fix integrate all nve/bpm/sphere",
        "thermo_style custom step time atoms vol pxx pyy pzz pxy cpu",
        "thermo_modify lost error flush yes",
        f"thermo {max(1, segment.last // 50)}",
        *guard.commands(),
    ]
    # a deform fix defined again after a restart takes up the deformation where
    # the checkpoint left it (LAMMPS keeps the box it started from); the run's
    # start and stop are the whole phase's
    if segment.start < compression_steps:
        lines += [
            "",
            "# 1. homogeneous compression to the target solid fraction",
            f"fix compress all deform 1 x final 0 {fmt(box)} y final 0 {fmt(box)} "
            f"z final 0 {fmt(box)} remap x",
            f"run {min(segment.end, compression_steps)} upto start 0 stop {compression_steps}",
        ]
    if segment.start < compression_steps < segment.end:
        lines.append("unfix compress")
    if segment.end > compression_steps or segment.is_last:
        lines += ["", "# 2. simple shear, Lees-Edwards: the box tilts in xy, velocities remapped"]
        if segment.start <= compression_steps:
            lines.append(
                f"velocity all ramp vx 0 {fmt(rate * box)} y 0 {fmt(box)} sum yes units box"
            )
        lines += [
            f"fix shear all deform 1 xy erate {fmt(rate)} remap v",
            *stress_commands(rate),
            f"variable strain equal {fmt(rate * plan.timestep)}*(step-{compression_steps})",
            f"fix stress all ave/time {sample_every} 1 {sample_every} v_strain {cols} "
            f"c_lammps_pressure[*] file {stress_file}",
            f"run {segment.end} upto start {compression_steps} stop {segment.last}",
        ]
    return "\n".join(lines) + "\n"
