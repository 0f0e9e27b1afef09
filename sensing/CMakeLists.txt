# sensing: lidar (Embree), optical flow, local map (OctoMap), planes (PCL).
