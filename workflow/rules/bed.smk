rule rainfall_bed:
    """Rain the rod mix onto the bottom wall and settle it; one bed serves every
    spreading run."""
    input:
        templates=rod_template_files,
    output:
        restart="results/beds/{mix}/bed.restart",
        rigid="results/beds/{mix}/bed.restart.rigid",
        dump="results/beds/{mix}/bed.dump",
        summary="results/beds/{mix}/bed.json",
    log:
        lammps="results/beds/{mix}/log.lammps",
        rule="results/logs/rainfall_bed/{mix}.log",
    benchmark:
        "results/benchmarks/rainfall_bed/{mix}.tsv"
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_bed"]
    params:
        fractions=config["rods"]["fractions"],
        material=config["material"],
        contact=config["contact"],
        domain=config["domain"],
        bed=config["bed"],
    script:
        "../scripts/rainfall_bed.py"
