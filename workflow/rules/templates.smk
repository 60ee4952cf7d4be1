rule rod_template:
    """Molecule file of one rod: overlapping spheres with the union's true mass
    properties in the header."""
    output:
        results("templates/rod_Ar{ar}.mol"),
    log:
        results("logs/rod_template/Ar{ar}.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("rod_template"),
        diameter=config["material"]["sphere_diameter"],
        density=config["material"]["density"],
        overlap=config["rods"]["overlap"],
    script:
        "../scripts/rod_template.py"
