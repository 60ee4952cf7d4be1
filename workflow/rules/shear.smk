SHEAR_RUN = results(catalogue.FOLDERS["shear_flow"])


rule shear_flow:
    """One shear-flow run: the rod lattice compressed to phi, then sheared
    at gamma-dot with Lees-Edwards boundaries; Eq. 7's stress over time."""
    input:
        rod_template_files(),
    output:
        stress=f"{SHEAR_RUN}/stress.txt",
        summary=f"{SHEAR_RUN}/run.json",
    log:
        lammps=f"{SHEAR_RUN}/log.lammps",
        rule=results(f"logs/shear_flow/{catalogue.below_kind('shear_flow')}.log"),
    benchmark:
        results(f"benchmarks/shear_flow/{catalogue.below_kind('shear_flow')}.tsv")
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_shear"]
    resources:
        runtime=predicted_runtime("shear_flow", 4320),
        tasks=config["run"]["ranks_shear"],
        mpi=MPI_LAUNCHER,
    params:
        code=code("shear_flow"),
        # the shear flow has no gravity
        material={
            "sphere_diameter": config["material"]["sphere_diameter"],
            "density": config["material"]["density"],
            "gravity": 0.0,
        },
        fractions=config["rods"]["fractions"],
        # nor a wall: no rolling resistance
        contact={**config["contact"], "rolling_friction": 0.0},
        shear=SHEAR_RUN_SETTINGS,
        checkpoint_steps=config["run"]["checkpoint_steps"],
    script:
        "../scripts/shear_flow.py"


rule shear_stress:
    """The steady state of one run: its window, P and sigma_xy averaged over
    it with their standard errors, and P*, gamma-dot*."""
    input:
        stress=f"{SHEAR_RUN}/stress.txt",
        summary=f"{SHEAR_RUN}/run.json",
    output:
        f"{SHEAR_RUN}/stress.json",
    log:
        results(f"logs/shear_stress/{catalogue.below_kind('shear_flow')}.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("shear_stress"),
        density=config["material"]["density"],
        k_n=config["contact"]["k_n"],
    script:
        "../scripts/shear_stress.py"


rule flow_curves:
    """Every shear-flow run in one table (Fig. 5's points)."""
    input:
        [
            results(f"{catalogue.folder('shear_flow', **row)}/stress.json")
            for row in SHEAR_RUNS.dataframe.to_dict("records")
        ],
    output:
        parquet=results("tables/flow_curves.parquet"),
        csv=report(
            results("tables/flow_curves.csv"),
            caption="../report/tables.rst",
            category="Jamming study",
        ),
    log:
        results("logs/flow_curves.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("flow_curves"),
    script:
        "../scripts/flow_curves.py"


rule phi_c:
    """The critical volume fraction from the flow curves, with its bracket."""
    input:
        results("tables/flow_curves.parquet"),
    output:
        report(
            results("tables/phi_c.json"),
            caption="../report/phi_c.rst",
            category="Jamming study",
        ),
    log:
        results("logs/phi_c.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("phi_c"),
    script:
        "../scripts/phi_c.py"


rule fig05_flow_curves:
    """P* against gamma-dot*, log-log, one curve per phi, phi_c marked."""
    input:
        curves=results("tables/flow_curves.parquet"),
        phi_c=results("tables/phi_c.json"),
    output:
        report(
            results("figures/fig05_flow_curves.png"),
            caption="../report/fig05.rst",
            category="Jamming study",
        ),
    log:
        results("logs/fig05_flow_curves.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("fig05_flow_curves"),
    script:
        "../scripts/fig05_flow_curves.py"
