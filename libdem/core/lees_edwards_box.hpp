#pragma once
// Periodic box in x with Lees-Edwards sliding images in y (paper, "Model and numerical method").
// Units: lengths in d0, times in sqrt(m0/kn). Convention: flow along +x, gradient along +y; the
// image of a point (x, y) in the cell above is (x + offset, y + Ly) and moves with vx + rate * Ly.
#include <cmath>
#include <cstdint>

namespace dem {

/// The result of the one Lees-Edwards displacement function: r_ij = r_i - image(r_j), and the
/// x-velocity the chosen image of j carries on top of v_j.
struct Separation {
    double dx;
    double dy;
    double image_vx;
};

class LeesEdwardsBox {
public:
    LeesEdwardsBox() = default;
    LeesEdwardsBox(double lx, double ly, double shear_rate, double dt)
        : lx_(lx), ly_(ly), rate_(shear_rate), dt_(dt) {
        setStep(0);
    }

    /// Lower corner of the primary cell (LAMMPS xlo, ylo); positions live in [lo, lo + L).
    void setOrigin(double xlo, double ylo) {
        xlo_ = xlo;
        ylo_ = ylo;
    }
    double xlo() const { return xlo_; }
    double ylo() const { return ylo_; }

    double lx() const { return lx_; }
    double ly() const { return ly_; }
    double area() const { return lx_ * ly_; }
    double shearRate() const { return rate_; }
    double dt() const { return dt_; }
    /// Current image offset in x of the cell above, wrapped into [0, Lx).
    double offset() const { return offset_; }
    /// The same offset centred into [-Lx/2, Lx/2) (LAMMPS's tilt range): the image shift the
    /// displacement function applies, which leaves dx within one fold of the nearest image.
    double imageOffset() const { return offset_ >= 0.5 * lx_ ? offset_ - lx_ : offset_; }
    /// x-velocity jump across the y boundary, rate * Ly.
    double shearVelocity() const { return rate_ * ly_; }
    /// Accumulated strain since shear start, kept apart from the wrapped offset (no precision
    /// loss).
    double strain() const { return strain_; }
    std::int64_t step() const { return step_; }

    /// The offset at `step` follows from the last reference point (shear start or a rate change)
    /// and the step count alone, so a restarted run computes bit-identical offsets.
    void setStep(std::int64_t step) {
        step_ = step;
        const double elapsed = dt_ * static_cast<double>(step - ref_step_);
        strain_ = ref_strain_ + rate_ * elapsed;
        offset_ = wrapOffset(ref_offset_ + rate_ * ly_ * elapsed);
    }

    /// A shear-rate change at the current step: later offsets grow from here at the new rate.
    void changeShearRate(double new_rate) {
        ref_step_ = step_;
        ref_offset_ = offset_;
        ref_strain_ = strain_;
        rate_ = new_rate;
    }

    /// Restore the reference point exactly (checkpoints, LAMMPS data files with a tilt).
    void setReference(std::int64_t ref_step, double ref_offset, double ref_strain) {
        ref_step_ = ref_step;
        ref_offset_ = wrapOffset(ref_offset);
        ref_strain_ = ref_strain;
        setStep(step_);
    }
    std::int64_t referenceStep() const { return ref_step_; }
    double referenceOffset() const { return ref_offset_; }
    double referenceStrain() const { return ref_strain_; }

    /// r_i - r_j to the nearest image of j. Exactly antisymmetric under i <-> j (every operation is
    /// a negation-exact IEEE operation), which keeps a full neighbour list Newton-exact.
    Separation separation(double xi, double yi, double xj, double yj) const {
        double dy = yi - yj;
        double dx = xi - xj;
        double image_vx = 0.0;
        const double shift = imageOffset(); // exact: offset_ - Lx loses nothing (Sterbenz)
        if (dy > 0.5 * ly_) {
            dy -= ly_;
            dx -= shift;
            image_vx = rate_ * ly_;
        } else if (dy < -0.5 * ly_) {
            dy += ly_;
            dx += shift;
            image_vx = -rate_ * ly_;
        }
        // dx lies in (-3/2 Lx, 3/2 Lx): one exact fold at most.
        if (dx > 0.5 * lx_)
            dx -= lx_;
        else if (dx < -0.5 * lx_)
            dx += lx_;
        return {dx, dy, image_vx};
    }

    /// Map a particle back into [xlo, xlo + Lx) x [ylo, ylo + Ly). Crossing the y boundary moves it
    /// to the image cell, so its x shifts by the offset and its vx by the shear velocity. Returns
    /// the shift applied to (x, y) so that callers can move reference positions with it.
    struct Shift {
        double dx;
        double dy;
    };
    Shift wrap(double& x, double& y, double& vx) const {
        Shift s{0.0, 0.0};
        const double xhi = xlo_ + lx_, yhi = ylo_ + ly_;
        if (y >= yhi) {
            y -= ly_;
            // With a non-zero origin the difference can round one ulp below ylo.
            if (y < ylo_) y = ylo_;
            x -= offset_;
            vx -= rate_ * ly_;
            s = {-offset_, -ly_};
        } else if (y < ylo_) {
            y += ly_;
            x += offset_;
            vx += rate_ * ly_;
            s = {offset_, ly_};
            // A tiny negative y rounds up to Ly itself: keep it inside the half-open cell.
            if (y >= yhi) y = std::nextafter(yhi, ylo_);
        }
        const double x_before = x;
        while (x >= xhi)
            x -= lx_;
        while (x < xlo_)
            x += lx_;
        if (x >= xhi) x = std::nextafter(xhi, xlo_);
        s.dx += x - x_before;
        return s;
    }

private:
    double wrapOffset(double value) const {
        double w = std::fmod(value, lx_);
        if (w < 0.0) w += lx_;
        if (w >= lx_) w -= lx_;
        return w;
    }

    double xlo_ = 0.0;
    double ylo_ = 0.0;
    double lx_ = 1.0;
    double ly_ = 1.0;
    double rate_ = 0.0;
    double dt_ = 1.0;
    std::int64_t step_ = 0;
    std::int64_t ref_step_ = 0;
    double ref_offset_ = 0.0;
    double ref_strain_ = 0.0;
    double offset_ = 0.0;
    double strain_ = 0.0;
};

} // namespace dem
