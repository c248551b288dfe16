// thread_team.h -- the calling thread's place in the current OpenMP team, or a team of one when
// built without OpenMP, for the loops that split work into fixed contiguous ranges per thread.
#ifndef GRANULAR_COMMON_THREAD_TEAM_H_
#define GRANULAR_COMMON_THREAD_TEAM_H_

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granular {

struct ThreadTeamPlace {
  int threads = 1;  // threads in the team
  int thread = 0;   // this thread's number, 0 .. threads - 1
};

inline ThreadTeamPlace CurrentThreadTeamPlace() {
#ifdef _OPENMP
  return {omp_get_num_threads(), omp_get_thread_num()};
#else
  return {};
#endif
}

}  // namespace granular

#endif  // GRANULAR_COMMON_THREAD_TEAM_H_
