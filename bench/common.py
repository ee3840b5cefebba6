"""What the benchmark scripts share: the paper's model I line and the results writer."""

#: model I (fluorocarbon line, L = 10 m): the paper's flexible pendulum, an elastic beam that
#: pushes when compressed (a tether's default is a line that goes slack)
MODEL_ONE_LINE = dict(length=10.0, diameter=1e-3, density=1780.0, youngs_modulus=1.3e9,
                      compression=True)


def write_report(path, lines):
    """Write a results table (Markdown lines) and echo it."""
    text = "\n".join(lines)
    with open(path, "w") as f:
        f.write(text)
    print(text)
