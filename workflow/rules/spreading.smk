rule spread_blade:
    """One spreading run: the super-ellipse blade crosses the bed at V."""
    input:
        restart="results/beds/rods/bed.restart",
        rigid="results/beds/rods/bed.restart.rigid",
        bed_dump="results/beds/rods/bed.dump",
        bed="results/beds/rods/bed.json",
    output:
        dump=f"results/spreading/rods/blade/{BLADE_RUNS.wildcard_pattern}/final.dump",
        summary=f"results/spreading/rods/blade/{BLADE_RUNS.wildcard_pattern}/run.json",
    log:
        lammps=f"results/spreading/rods/blade/{BLADE_RUNS.wildcard_pattern}/log.lammps",
        rule=f"results/logs/spread_blade/{BLADE_RUNS.wildcard_pattern}.log",
    benchmark:
        f"results/benchmarks/spread_blade/{BLADE_RUNS.wildcard_pattern}.tsv"
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_spreading"]
    params:
        run_params=BLADE_RUNS.instance,
        material=config["material"],
        contact=config["contact"],
        domain=config["domain"],
        blade=config["blade"],
        run=config["run"],
    script:
        "../scripts/spread_blade.py"


rule analyse_run:
    """phi_s (radical Voronoi) and epsilon (Eq. 11) of one spread bed."""
    input:
        dump="results/spreading/{path}/final.dump",
        summary="results/spreading/{path}/run.json",
    output:
        "results/spreading/{path}/metrics.json",
    log:
        "results/logs/analyse_run/{path}.log",
    conda:
        "../envs/powderbed.yaml"
    params:
        diameter=config["material"]["sphere_diameter"],
        analysis=config["analysis"],
    script:
        "../scripts/analyse_run.py"


rule spreading_table:
    """Every run's parameters and bed quality in one table."""
    input:
        expand(
            "results/spreading/rods/blade/{params}/metrics.json",
            params=BLADE_RUNS.instance_patterns,
        ),
    output:
        parquet="results/tables/spreading.parquet",
        csv="results/tables/spreading.csv",
    log:
        "results/logs/spreading_table.log",
    conda:
        "../envs/powderbed.yaml"
    script:
        "../scripts/spreading_table.py"
