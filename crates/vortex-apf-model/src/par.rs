//! Work spread over the CPU's cores where the platform has threads (the `native` feature, with
//! rayon), and done in order where it has not (the browser). Callers get the same results
//! either way: every helper keeps the order of its input.

#[cfg(feature = "native")]
use rayon::prelude::*;

/// `f(i)` for every `i` in `0..n`, in order.
pub fn map_indices<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "native")]
    return (0..n).into_par_iter().map(f).collect();
    #[cfg(not(feature = "native"))]
    return (0..n).map(f).collect();
}

/// [`map_indices`] for items whose costs differ widely (robots of a basin map: one collides at
/// its first step, its neighbour circles to the iteration limit), handed out in runs of at
/// most [`UNEVEN_RUN`]: rayon's own split leaves each thread a last run of up to a quarter of
/// the items, which no other thread can take over, so one core idled while the other finished
/// a slow band.
pub fn map_indices_uneven<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "native")]
    return (0..n)
        .into_par_iter()
        .with_max_len(UNEVEN_RUN)
        .map(f)
        .collect();
    #[cfg(not(feature = "native"))]
    return (0..n).map(f).collect();
}

/// The most items of [`map_indices_uneven`] one thread takes at a time.
pub const UNEVEN_RUN: usize = 64;

/// `f(item)` for every item of `items`, in order.
pub fn map_slice<S: Sync, T: Send>(items: &[S], f: impl Fn(&S) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "native")]
    return items.par_iter().map(f).collect();
    #[cfg(not(feature = "native"))]
    return items.iter().map(f).collect();
}

/// `f(j, row)` for each row `j` of a row-major `plane` of `width`, which may change the row.
pub fn for_each_row<T: Send>(
    width: usize,
    plane: &mut [T],
    f: impl Fn(usize, &mut [T]) + Sync + Send,
) {
    #[cfg(feature = "native")]
    plane
        .par_chunks_mut(width)
        .enumerate()
        .for_each(|(j, row)| f(j, row));
    #[cfg(not(feature = "native"))]
    plane
        .chunks_mut(width)
        .enumerate()
        .for_each(|(j, row)| f(j, row));
}

/// `f(j, a_row, b_row, c_row)` for each row `j` of three equal row-major planes of `width`.
pub(crate) fn for_each_row3<T: Send>(
    width: usize,
    planes: [&mut [T]; 3],
    f: impl Fn(usize, &mut [T], &mut [T], &mut [T]) + Sync + Send,
) {
    let [a, b, c] = planes;
    #[cfg(feature = "native")]
    a.par_chunks_mut(width)
        .zip(b.par_chunks_mut(width))
        .zip(c.par_chunks_mut(width))
        .enumerate()
        .for_each(|(j, ((a, b), c))| f(j, a, b, c));
    #[cfg(not(feature = "native"))]
    a.chunks_mut(width)
        .zip(b.chunks_mut(width))
        .zip(c.chunks_mut(width))
        .enumerate()
        .for_each(|(j, ((a, b), c))| f(j, a, b, c));
}

/// `f(j, row)` for each row `j` of a row-major `plane` of `width`, which may change the row;
/// returns the largest of the values `f` returns (0 for an empty plane).
pub fn max_over_rows<T: Send>(
    width: usize,
    plane: &mut [T],
    f: impl Fn(usize, &mut [T]) -> f64 + Sync + Send,
) -> f64 {
    #[cfg(feature = "native")]
    return plane
        .par_chunks_mut(width)
        .enumerate()
        .map(|(j, row)| f(j, row))
        .reduce(|| 0.0, f64::max);
    #[cfg(not(feature = "native"))]
    return plane
        .chunks_mut(width)
        .enumerate()
        .map(|(j, row)| f(j, row))
        .fold(0.0, f64::max);
}

/// How many threads `map_indices` and friends spread over.
pub fn threads() -> usize {
    #[cfg(feature = "native")]
    return rayon::current_num_threads();
    #[cfg(not(feature = "native"))]
    return 1;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_the_input_order() {
        assert_eq!(map_indices(5, |i| i * i), [0, 1, 4, 9, 16]);
        let squares: Vec<usize> = (0..1000).map(|i| i * i).collect();
        assert_eq!(map_indices_uneven(1000, |i| i * i), squares);
        assert_eq!(map_slice(&[3, 1, 2], |x| x + 1), [4, 2, 3]);
        let mut plane = vec![0; 6];
        for_each_row(2, &mut plane, |j, row| {
            row.iter_mut()
                .enumerate()
                .for_each(|(i, v)| *v = 10 * j + i)
        });
        assert_eq!(plane, [0, 1, 10, 11, 20, 21]);
        let (mut a, mut b, mut c) = (vec![0; 6], vec![0; 6], vec![0; 6]);
        for_each_row3(3, [&mut a, &mut b, &mut c], |j, a, b, c| {
            for i in 0..3 {
                (a[i], b[i], c[i]) = (j, i, j * 3 + i);
            }
        });
        assert_eq!(
            (a, b, c),
            (
                vec![0, 0, 0, 1, 1, 1],
                vec![0, 1, 2, 0, 1, 2],
                (0..6).collect()
            )
        );
    }
}
