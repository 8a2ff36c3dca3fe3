"""Small helpers the figures share: a CSV with a comment line, the sample s.d., a run's k/k0
series on a grid of times."""
import csv
import statistics


def write_csv(path, header, rows, comment):
    """A CSV file: one comment line (what it holds), the header, the rows."""
    with open(path, "w", newline="") as f:
        f.write(f"# {comment}\n")
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


def sd(values):
    """The sample standard deviation; 0 for a single value."""
    return statistics.stdev(values) if len(values) > 1 else 0.0


def interpolate(series, grid, column="k_over_k0"):
    """A column (k/k0) of a run's series at the times of `grid` (t~), linear between rows, held past the end."""
    t = [float(r["time_tilde"]) for r in series]
    k = [float(r[column]) for r in series]
    values, j = [], 0
    for g in grid:
        while j + 1 < len(t) and t[j + 1] < g:
            j += 1
        if j + 1 >= len(t) or g <= t[0]:
            values.append(k[-1] if g > t[-1] else k[0])
        else:
            w = (g - t[j]) / (t[j + 1] - t[j])
            values.append((1 - w) * k[j] + w * k[j + 1])
    return values
